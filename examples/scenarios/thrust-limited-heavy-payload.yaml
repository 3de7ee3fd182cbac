# Thrust-limited heavy payload (beyond the paper): 1.2 kg under a 1.008 kg quadrotor whose four
# rotors make at most 6 N each (24 N in all), a thrust-to-weight ratio of 24/(2.208 g) = 1.11.
# The climb to the paper's set point saturates the rotors; while they are saturated the mass
# estimator holds its estimate (rotors.freeze_estimator_when_saturated), so it does not wind up.
# `slung capacity` finds the heaviest payload this vehicle can still fly (docs/capacity.md).
name: thrust-limited-heavy-payload
payload:
  mass: 1.2
trajectory:
  type: set_point
  position: [1, 1, 1]
rotors:
  frame: x
  arm_length: 0.17          # m
  yaw_coefficient: 0.016    # m
  max_thrust: 6.0           # N per rotor
  time_constant: 0.02       # s, motor lag
  freeze_estimator_when_saturated: true
simulation:
  duration: 20
