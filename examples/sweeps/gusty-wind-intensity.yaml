# Wind-intensity campaign: the gusty-wind scenario (paper p2p flight, 1 kg, 3 m/s mean wind,
# Dryden turbulence, a side gust) flown 200 times with the turbulence intensity (four levels,
# from calm to twice the scenario's "light" turbulence) and the payload mass drawn at random;
# every flight has its own turbulence realisation (seeded from the campaign seed and the
# flight index). Turbulent flights cost about 10 times more than calm ones (CVODE restarts at
# every turbulence sample), so this takes about 15 s on 2 cores.
#   build/bin/slung sweep examples/sweeps/gusty-wind-intensity.yaml --out out/sweep-wind
scenario: ../scenarios/gusty-wind.yaml
seed: 6
mode: monte_carlo
flights: 200
parameters:
  - key: wind.turbulence.sigma
    choice: [[0, 0, 0], [0.75, 0.75, 0.4], [1.5, 1.5, 0.77], [3, 3, 1.5]]   # m/s
  - key: payload.mass
    uniform: {min: 0.5, max: 1.2}                                         # kg
# The var-param law has no integral action: the 3 m/s mean wind alone leaves about 0.56 m of
# steady error (drag balanced by a position offset), so the limit is set above that to show
# what the turbulence adds.
failure:
  steady_state_position_error: 0.7                                        # m
