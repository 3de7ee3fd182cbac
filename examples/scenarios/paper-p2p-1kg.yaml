# Paper Sec. IV-A (trajectory 1, point to point) with a 1 kg payload of unknown mass.
# Every key not given here takes its default (docs/scenarios.md), which is the paper's value
# where the paper gives one.
name: paper-p2p-1kg
payload:
  mass: 1              # kg, true payload mass (the controller does not know it)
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
simulation:
  duration: 20
