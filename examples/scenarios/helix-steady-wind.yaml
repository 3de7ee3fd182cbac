# The paper's helix (1 kg, Sec. IV-B) flown in a 3 m/s steady wind with payload drag: a tracking
# case in wind, where the disturbance-adaptive controller's swing reference (docs/disturbance.md
# §10) leans the payload into the turn. The wind section of `slung reproduce` flies it with each
# controller: slung simulate examples/scenarios/helix-steady-wind.yaml --set controller.type=C
name: helix-steady-wind
payload:
  mass: 1
initial_state:
  position: [1, 0, 0]   # m, p_0 (on the helix at t = 0)
trajectory:
  type: helix
  radius: 1.0
  angular_rate: 0.3
  climb_rate: 0.3
controller:
  type: disturbance_adaptive
  gain_schedule: paper
  initial_mass_estimate: 0.0
disturbance:
  drag: {enabled: true, mu1: 0.172, mu2: 0.0025}
wind:
  mean: [3, 0, 0]                 # m/s
  payload_drag: {enabled: true}   # 0.2-m sphere: mu2 = 0.009 N s^2/m^2
simulation:
  duration: 20
