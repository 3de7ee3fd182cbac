# Wind-intensity campaign: the gusty-wind scenario (paper p2p flight, 1 kg, 3 m/s mean wind,
# Dryden turbulence, a side gust) flown 1,000 times with the turbulence intensity (one sigma
# for the horizontal axes, half of it vertically as in the scenario) and the payload mass
# drawn at random; every flight has its own turbulence realisation (seeded from the campaign
# seed and the flight index). This is also the throughput benchmark of docs/sweeps.md.
#   build/bin/slung sweep examples/sweeps/gusty-wind-intensity.yaml --out out/sweep-wind
scenario: ../scenarios/gusty-wind.yaml
seed: 6
mode: monte_carlo
flights: 1000
parameters:
  - key: wind.turbulence.sigma
    choice: [[0, 0, 0], [0.75, 0.75, 0.4], [1.5, 1.5, 0.77], [3, 3, 1.5]]   # m/s
  - key: payload.mass
    uniform: {min: 0.5, max: 1.2}                                         # kg
failure:
  steady_state_position_error: 0.1                                        # m
