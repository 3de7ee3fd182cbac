# Monte Carlo robustness campaign on the paper's point-to-point case: unknown payload mass,
# uncertain cable length, a wrong initial mass estimate and two gain schedules (the paper's
# Table 2 and the designed one), 1,000 flights of 20 s. This is the throughput benchmark of
# docs/sweeps.md (about 10 s on 2 cores).
#   build/bin/slung sweep examples/sweeps/p2p-monte-carlo.yaml --out out/sweep-mc
scenario: ../scenarios/paper-p2p-1kg.yaml
seed: 2024
mode: monte_carlo
flights: 1000
parameters:
  - key: payload.mass
    uniform: {min: 0.2, max: 1.4}                    # kg
  - key: vehicle.cable_length
    uniform: {min: 0.7, max: 1.3}                    # m
  - key: controller.initial_mass_estimate
    uniform: {min: 0.0, max: 1.0}                    # kg
  - key: controller.gain_schedule
    choice: [paper, ../schedules/designed.yaml]      # relative to the scenario file
failure:
  steady_state_position_error: 0.05                  # m
  peak_swing: 0.5                                    # rad
