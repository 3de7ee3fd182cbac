# A steady 3 m/s wind along x on the paper's point-to-point flight with a 0.8 kg payload (drag on
# the quadrotor and on the payload, relative to the air), flown by the disturbance-adaptive
# controller, which estimates and cancels the persistent force (docs/disturbance.md). With
# `--set controller.type=var_param` the vehicle settles 0.56 m downwind of the set point.
name: steady-wind-disturbance-adaptive
payload:
  mass: 0.8
trajectory:
  type: set_point
  position: [1, 1, 1]
controller:
  type: disturbance_adaptive
wind:
  mean: [3, 0, 0]                 # m/s
  payload_drag: {enabled: true}
simulation:
  duration: 30
