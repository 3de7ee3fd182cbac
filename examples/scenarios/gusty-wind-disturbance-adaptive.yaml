# gusty-wind.yaml flown by the disturbance-adaptive controller (docs/disturbance.md).
# Gusty wind (beyond the paper): the paper's point-to-point flight with 1 kg, in a 3 m/s mean
# wind along x with light Dryden turbulence and a 1-cosine side gust. The drag law (eq. 94) acts
# on the velocity relative to the air, on the quadrotor and on the payload.
# Turbulence: MIL-F-8785C low-altitude model at h = 3 m (10 ft) for "light" turbulence
# (W20 = 15 kn): sigma_w = 0.1 W20 = 0.77 m/s, sigma_u = sigma_v = sigma_w/(0.177 + 0.000823 h)^0.4
# = 1.5 m/s (h in ft), L_w = h = 3 m, L_u = L_v = h/(0.177 + 0.000823 h)^1.2 = 23 m.
# docs/real-conditions.md explains each key.
name: gusty-wind-disturbance-adaptive
seed: 7
controller:
  type: disturbance_adaptive
payload:
  mass: 1.0
trajectory:
  type: set_point
  position: [1, 1, 1]
wind:
  mean: [3, 0, 0]                 # m/s
  turbulence:
    sigma: [1.5, 1.5, 0.77]       # m/s
    scale_length: [23, 23, 3]     # m
    airspeed: 3                   # m/s: the mean wind carries the frozen field past the vehicle
  gusts:
    - {start: 10, duration: 2, amplitude: 3, direction: [0, 1, 0]}
  payload_drag: {enabled: true}   # 0.2-m sphere: mu2 = 0.009 N s^2/m^2
simulation:
  duration: 20
