# Snatch load against the climb rate at a pick-up: the pick-up-from-ground scenario flown with
# the reference climbing at 0.25 to 2 m/s. The faster the vehicle climbs when the cable
# reaches its length, the larger the snatch: the energy it takes out grows as the square of the
# climb rate (impact_energy) and the peak tension right after it grows with it (the impulse
# itself is instantaneous in the rigid-cable model). The failure limit marks a cable rated for
# 5.6 N (1.14 times the payload's weight): the fastest climbs exceed it. At 0.25 m/s the payload
# is lifted, lands once more and is picked up again (two slack intervals).
#   build/bin/slung sweep examples/sweeps/pickup-climb-rate.yaml --out out/sweep-pickup
scenario: ../scenarios/pickup-from-ground.yaml
seed: 1
mode: grid
parameters:
  - key: trajectory.climb_rate
    values: [0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 2.0]   # m/s
metrics: [peak_tension, slack_time, impact_energy, slack_intervals, final_position_error]
failure:
  peak_tension: 5.6                                  # N
