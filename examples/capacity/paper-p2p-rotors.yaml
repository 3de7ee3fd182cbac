# `slung capacity` on the paper's point-to-point task (Sec. IV-A) with thrust-limited rotors.
# The payload mass is what the capacity search varies (payload.mass is only its value for
# `slung simulate`). docs/capacity.md.
name: paper-p2p-rotors
payload:
  mass: 1              # kg (capacity bisects this)
initial_state:
  position: [0, 0, 0]   # m, p_0
trajectory:
  type: set_point
  position: [1, 1, 1]   # m, p_d
controller:
  type: var_param
  gain_schedule: paper  # Table 2
  initial_mass_estimate: 0.0
disturbance:
  drag: {enabled: true, mu1: 0.172, mu2: 0.0025}
rotors:
  frame: x
  max_thrust: 6         # N per rotor: 4 f_max = 24 N, thrust-to-weight 2.43 empty
  time_constant: 0.02   # s, motor lag
simulation:
  duration: 20
