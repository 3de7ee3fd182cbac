# The design that produced examples/schedules/designed-constrained.yaml:
#   slung design examples/designs/constrained.yaml \
#       --out examples/schedules/designed-constrained.yaml
# default.yaml with every further constraint on (docs/design.md, "Constraints"): real rotors,
# no channel worse than Table 2 on any design case, and the guarantees of `slung verify`.
name: constrained
parametrisation:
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
objective:
  scenarios:
    - ../scenarios/paper-p2p-0.5kg.yaml
    - ../scenarios/paper-helix-0.5kg.yaml
  masses: [0.1, 0.4, 0.7, 1.0]     # kg; 1.2 kg leaves the 24-N rotors T/W 1.11, too little to climb like Table 2
  weights: {x: 1, y: 1, z: 1, alpha: 1, beta: 1}
  log_period: 0.01                 # s
constraints:
  margin: 0.1                      # 1/s, on the grid and in every certificate below
  stability_masses: {min: 0.0, max: 1.5, step: 0.01}
  max_thrust: 30                   # N total; the rotor limits below cap it at 24 N
  rotor_limits: true               # 0-6 N per rotor (the scenarios' `rotors:` defaults)
  reference:                       # no channel IAE above Table 2's
    schedule: ../schedules/paper-table2.yaml
    compare: channel_total         # each channel summed over the cases
  continuum: true                  # A2 proven at every mass of 0-1.5 kg, not only the grid
  model_uncertainty:               # true cable 0.5-1.5 m, attitude loop down to 15 rad/s
    cable_length: {min: 0.5, max: 1.5}
    attitude_frequency: 15
  moving_estimate: {}              # a common Lyapunov matrix: any rate of the estimate
start: ../schedules/paper-table2.yaml   # Table 2 at the knots (swing gains at 0 kg lifted to the bounds)
smooth_stage: {enabled: false, max_iterations: 60, mass_step: 0.1}
global_stage: {enabled: false, max_evaluations: 200, seed: 1}
local_stage: {max_evaluations: 600, initial_step: 0.3, xtol_rel: 1.0e-4}
report:
  scenarios:
    - ../scenarios/paper-p2p-0.5kg.yaml
    - ../scenarios/paper-p2p-1kg.yaml
    - ../scenarios/paper-helix-0.5kg.yaml
    - ../scenarios/paper-helix-1kg.yaml
