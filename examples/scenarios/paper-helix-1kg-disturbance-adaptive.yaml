# Paper Sec. IV-B (helix) with a 1 kg payload, flown by the disturbance-adaptive controller
# (docs/disturbance.md): the circling drag no longer leaves a tracking offset.
name: paper-helix-1kg-disturbance-adaptive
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
simulation:
  duration: 20
