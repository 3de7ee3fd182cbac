# Payload change in flight (beyond the paper): hovering at 1 m with a light 0.2 kg hook, the
# vehicle picks up a 1 kg payload at t = 10 s and releases it at t = 25 s (back to the hook).
# The mass estimate, starting at 0, should follow each change.
name: payload-pickup-release
payload:
  mass: 0.2
  changes:
    - {time: 10, mass: 1.0}
    - {time: 25, mass: 0.2}
initial_state:
  position: [0, 0, 1]
trajectory:
  type: set_point
  position: [0, 0, 1]
simulation:
  duration: 40
