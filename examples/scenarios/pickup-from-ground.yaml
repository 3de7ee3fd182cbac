# Pick-up from the ground (beyond the paper): a 0.5 kg payload rests on the ground below the
# vehicle, which hovers 0.2 m above it on a 1-m cable (0.8 m of slack). The reference climbs
# straight up at 1 m/s (a helix of zero turn rate). The vehicle climbs on its own until the cable
# reaches its length: the cable snatches the payload off the ground (inelastic,
# vehicle.cable.restitution: 0), summary.json's "cable" object gives the snatch load (the peak
# tension) and the mode column shows on ground (2), then in the air. The mass estimate is held
# while the cable is slack and adapts from the snatch on.
#   build/bin/slung simulate examples/scenarios/pickup-from-ground.yaml --out out/pickup
name: pickup-from-ground
payload:
  mass: 0.5
  initial: on_ground
  ground_height: 0
initial_state:
  position: [0, 0, 0.2]
trajectory:
  type: helix
  radius: 1.0e-6          # m: a vertical climb (the helix needs a positive radius)
  angular_rate: 0
  climb_rate: 1.0         # m/s
  center: [-1.0e-6, 0, 0.2]
simulation:
  duration: 8
