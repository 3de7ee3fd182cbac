# Release mid-flight (beyond the paper): the paper's point-to-point flight with 1 kg; at
# t = 12 s the payload is released (it detaches; the 0.05 kg hook, payload.hook_mass, stays on
# the cable). The controller still believes in 1 kg: the vehicle jumps up until the estimate
# falls to the hook's mass. summary.json's cable.releases gives where the payload left the hook.
#   build/bin/slung simulate examples/scenarios/release-mid-flight.yaml --out out/release
name: release-mid-flight
payload:
  mass: 1.0
  hook_mass: 0.05
  changes:
    - {time: 12, release: true}
trajectory:
  type: set_point
  position: [1, 1, 1]
simulation:
  duration: 25
