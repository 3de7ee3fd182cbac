# The design that produced examples/schedules/designed.yaml:
#   slung design examples/designs/default.yaml --out examples/schedules/designed.yaml
# docs/design.md explains every key; units are SI (kg, s, N, 1/s, 1/s^2).
name: default
parametrisation:
  knots: [0.0, 0.4, 0.8, 1.2]      # kg; constant extrapolation beyond the last knot
  interpolation: monotone_cubic    # or linear
  gains:                           # the same range at every knot; x and y share their gains
    kpq_xy: {min: 0.2, max: 10, initial: 1.0}   # 1/s^2 (Table 2: 1)
    kpq_z:  {min: 1.0, max: 30, initial: 6.0}   # 1/s^2 (Table 2: 6)
    kdq_xy: {min: 0.5, max: 15, initial: 3.0}   # 1/s   (Table 2: 0.6(5 - m))
    kdq_z:  {min: 1.0, max: 20, initial: 7.0}   # 1/s   (Table 2: 7)
    kpl:    {min: 0.1, max: 20, initial: 2.0}   # 1/s^2 (Table 2: 16m/5)
    kdl:    {min: 0.1, max: 15, initial: 1.5}   # 1/s   (Table 2: 2m)
    km:     {fixed: 0.3333333333333333}         # kg s/m (Table 2: 1/3)
objective:
  scenarios:                       # flown at every mass below, from m_hat(0) = 0
    - ../scenarios/paper-p2p-0.5kg.yaml
    - ../scenarios/paper-helix-0.5kg.yaml
  masses: [0.1, 0.4, 0.7, 1.0, 1.2]   # kg, true payload masses
  weights: {x: 1, y: 1, z: 1, alpha: 1, beta: 1}
  log_period: 0.01                 # s
constraints:
  margin: 0.1                      # 1/s: max Re(eig A2) <= -margin at every mass below
  stability_masses: {min: 0.0, max: 1.5, step: 0.01}
  max_thrust: 30                   # N, over every simulated flight
start: smooth                      # Ipopt H2 stage from the initial gains
smooth_stage: {enabled: true, max_iterations: 60, mass_step: 0.1}
global_stage: {enabled: false, max_evaluations: 200, seed: 1}
local_stage: {max_evaluations: 600, initial_step: 0.3, xtol_rel: 1.0e-4}
report:                            # compared against Table 2 in the summary
  scenarios:
    - ../scenarios/paper-p2p-0.5kg.yaml
    - ../scenarios/paper-p2p-1kg.yaml
    - ../scenarios/paper-helix-0.5kg.yaml
    - ../scenarios/paper-helix-1kg.yaml
