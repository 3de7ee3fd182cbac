# Grid campaign on the paper's point-to-point case (Sec. IV-A): true payload mass x the
# controller's initial mass estimate, 6 x 5 = 30 flights of 20 s. Shows how far from the truth
# the estimate may start and still converge, and how the tracking error grows with the mass.
#   build/bin/slung sweep examples/sweeps/p2p-mass-grid.yaml --out out/sweep-grid
scenario: ../scenarios/paper-p2p-1kg.yaml   # relative to this file
seed: 1
mode: grid
parameters:
  - key: payload.mass
    values: [0.25, 0.5, 0.75, 1.0, 1.25, 1.5]        # kg
  - key: controller.initial_mass_estimate
    linspace: {min: 0.0, max: 1.6, count: 5}         # kg: 0, 0.4, ..., 1.6
metrics: [position_iae, steady_state_position_error, settling_time, peak_swing,
          residual_swing, final_mass_estimate, relative_mass_error]
failure:
  steady_state_position_error: 0.05                  # m over the last 2 s
