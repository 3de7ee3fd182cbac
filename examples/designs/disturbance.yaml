# The design that produced examples/schedules/designed-disturbance.yaml:
#   slung design examples/designs/disturbance.yaml \
#       --out examples/schedules/designed-disturbance.yaml --plots docs/figures/design/disturbance
# The disturbance-adaptive controller (docs/disturbance.md): its mass schedule and the
# horizontal adaptation rate of its force estimate designed together, on calm, helix (drag)
# and wind flights, against real rotors and the 14-state loop's stability margin.
name: disturbance
parametrisation:
  controller: disturbance_adaptive   # fly and certify A2 with m_hat and delta_hat (14 states)
  knots: [0.0, 0.4, 0.8, 1.2]      # kg; constant extrapolation beyond the last knot
  interpolation: monotone_cubic
  gains:
    kpq_xy: {min: 0.2, max: 10, initial: 1.0}   # 1/s^2
    kpq_z:  {min: 1.0, max: 30, initial: 6.0}   # 1/s^2
    kdq_xy: {min: 0.5, max: 15, initial: 3.0}   # 1/s
    kdq_z:  {min: 1.0, max: 20, initial: 7.0}   # 1/s
    kpl:    {min: 0.1, max: 20, initial: 2.0}   # 1/s^2
    kdl:    {min: 0.1, max: 15, initial: 1.5}   # 1/s
    km:     {fixed: 0.3333333333333333}         # kg s/m
  disturbance:                     # one value for all masses
    rate_xy:    {min: 0.05, max: 5, initial: 1.0}   # 1/s, c_x = c_y (the default 1)
    rate_z:     {fixed: 0}         # steady vertical forces go to m_hat
    leakage_xy: {fixed: 0}         # a horizontal leakage would leave a steady offset
    leakage_z:  {fixed: 1}         # 1/s
objective:
  scenarios:                       # each flown at every mass below with this controller
    - ../scenarios/paper-p2p-0.5kg.yaml                    # calm point to point, 20 s
    - ../scenarios/paper-helix-0.5kg.yaml                  # the helix with drag, 20 s
    - ../scenarios/steady-wind-disturbance-adaptive.yaml   # 3 m/s steady wind, 30 s
    - ../scenarios/gusty-wind.yaml                         # turbulence and a gust, 20 s
  masses: [0.2, 0.6, 1.0]          # kg
  weights: {x: 1, y: 1, z: 1, alpha: 1, beta: 1}
  log_period: 0.01                 # s
constraints:
  margin: 0.1                      # 1/s: the 14-state loop's max Re(lambda) <= -0.1 on the grid
  stability_masses: {min: 0.0, max: 1.5, step: 0.01}
  max_thrust: 30                   # N total; the rotor limits below cap it at 24 N
  rotor_limits: true               # 0-6 N per rotor (the scenarios' `rotors:` defaults)
  continuum: true                  # A2 (the schedule's var_param loop) proven on all of 0-1.5 kg
start: initial
smooth_stage: {enabled: false, max_iterations: 60, mass_step: 0.1}
global_stage: {enabled: false, max_evaluations: 200, seed: 1}
local_stage: {max_evaluations: 300, initial_step: 0.3, xtol_rel: 1.0e-4}
report:
  scenarios:                       # flown as written, with this controller
    - ../scenarios/paper-p2p-0.5kg.yaml
    - ../scenarios/paper-p2p-1kg.yaml
    - ../scenarios/paper-helix-0.5kg.yaml
    - ../scenarios/paper-helix-1kg.yaml
    - ../scenarios/steady-wind-disturbance-adaptive.yaml
    - ../scenarios/gusty-wind.yaml
