# Fast descent (beyond the paper): hovering at 10 m with a 0.5 kg payload, the vehicle is sent
# to a set point 8 m below. The position loop asks for more downward acceleration than gravity,
# the cable tension falls through zero and the cable goes slack; braking near the set point
# makes the vehicle slow down first, the payload catches up with the end of the cable and the
# cable tightens with a snatch (inelastic, vehicle.cable.restitution: 0). summary.json's "cable"
# object lists the mode changes, the slack time, the peak tension and the snatch energy.
name: fast-descent-slack
payload:
  mass: 0.5
initial_state:
  position: [0, 0, 10]
trajectory:
  type: set_point
  position: [0, 0, 2]
vehicle:
  cable:
    restitution: 0
simulation:
  duration: 10
