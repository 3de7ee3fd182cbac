# Noisy sensors and digital control (beyond the paper): the paper's point-to-point flight with
# 1 kg, but the controllers see the state through a 200 Hz sampled, noisy sensor, the swing
# angles and rates come from a Kalman filter on the measured angles (the swing rates are not
# measured), and thrust and torque are held between samples (one period of computation delay).
# Noise levels are those of a motion-capture / visual-inertial setup with a cable-angle encoder
# (docs/measurement.md).
name: noisy-sensors
seed: 11
payload:
  mass: 1.0
trajectory:
  type: set_point
  position: [1, 1, 1]
measurement:
  sample_period: 0.005    # s
  noise:
    position: 0.01        # m
    velocity: 0.02        # m/s
    attitude: 0.005       # rad
    body_rates: 0.01      # rad/s
    swing: 0.01           # rad, on alpha and beta
  swing_estimator:
    type: kalman
    process_noise: 0.01   # rad^2/s^3
  hold_controls: true
simulation:
  duration: 20
