# Gust strong enough to slacken the cable (beyond the paper): a light, bulky 0.3 kg payload
# (drag 0.1 N s^2/m^2, a box of about 0.4 m) hovers 1 m below the vehicle at 5 m. A 1-cosine
# updraft of 8 m/s lifts the payload harder than its weight: the cable goes slack, the payload
# rises towards the vehicle and falls back when the gust passes, and the cable tightens with a
# snatch. The mass estimate is held while the cable is slack.
#   build/bin/slung simulate examples/scenarios/gust-slack.yaml --out out/gust-slack
name: gust-slack
payload:
  mass: 0.3
initial_state:
  position: [0, 0, 5]
controller:
  initial_mass_estimate: 0.3
trajectory:
  type: set_point
  position: [0, 0, 5]
wind:
  gusts:
    - {start: 3, duration: 2, amplitude: 8, direction: [0, 0, 1]}
  payload_drag: {enabled: true, mu2: 0.1}
simulation:
  duration: 12
