# The controllers in steady wind: the 0.8 kg set-point flight of
# examples/scenarios/steady-wind-disturbance-adaptive.yaml (drag on the quadrotor and the
# payload, 30 s) flown by var_param, disturbance_adaptive and smc over the mean wind's speed
# (0 to 6 m/s along x) and direction (3 m/s from 0° to 180° in 45° steps). A flight "fails"
# when its steady position error (the mean of ‖e_p‖ over the last 2 s) exceeds 5 cm. 27 flights,
# about half a minute on 2 cores:
#   build/bin/slung sweep examples/sweeps/wind-direction-speed.yaml --out out/sweep-wind-direction
# summary.md gives the mean metrics per controller and per wind; flights.csv one row per flight.
scenario: ../scenarios/steady-wind-disturbance-adaptive.yaml
mode: grid
parameters:
  - key: controller.type
    values: [var_param, disturbance_adaptive, smc]
  - key: wind.mean
    values:                                  # m/s
      - [0, 0, 0]
      - [1.5, 0, 0]
      - [3, 0, 0]
      - [4.5, 0, 0]
      - [6, 0, 0]
      - [2.1213203, 2.1213203, 0]            # 3 m/s at 45°
      - [0, 3, 0]                            # 90°
      - [-2.1213203, 2.1213203, 0]           # 135°
      - [-3, 0, 0]                           # 180°
metrics: [steady_state_position_error, final_position_error, position_iae, peak_swing,
          final_mass_estimate]
failure:
  steady_state_position_error: 0.05          # m
