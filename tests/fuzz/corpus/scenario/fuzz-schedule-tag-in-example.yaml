# Paper Sec. IV-B (trajectory 2, helix p_d = [cos 0.3t, sin 0.3t, 0.3t]) with a 0.5 kg payload.
name: paper-helix-0.5kg
payload:
  mass: 0.5
initial_state:
  position: [1, 0, 0]   # m, p_0 (on the helix at t = 0)
trajectory:
  type: helix
  radius: 1.0
  angular_rate: 0.3
  climb_rate: 0.3
controller:
  type: var_param
  gain_schedule: !paper
  initial_mass_estimate: 0.0
disturbance:
  drag: {enabled: true, mu1: 0.172, mu2: 0.0025}
simulation:
  duration: 20
