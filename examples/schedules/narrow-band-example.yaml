# A schedule that passes `slung verify` on the default 0.05 kg grid but is NOT stable between
# two grid points: for testing `slung verify --continuum` (docs/stability.md §11).
# Between the knots at 0.70 and 0.75 kg the straight lines take K_pq from 0.5 to 8 while K_dL
# falls from 4 to 0.1; in the swing block's Hurwitz determinant
#   a3 a2 a1 - a1^2 - a3^2 a0 = (g/L) [(d + d_L)(d k_L - d_L k) + (g/L) d d_L]
# the product d_L k peaks inside the interval, and the determinant is negative on a band of
# about 1 g around 0.72 kg. Both knots are stable, so every grid mass passes.
type: knots
interpolation: linear
knots:
  - {mass: 0.0, kpq: [0.5, 0.5, 6], kdq: [0.5, 0.5, 7], kpl: [1, 1], kdl: [4, 4], km: 0.333}
  - {mass: 0.70, kpq: [0.5, 0.5, 6], kdq: [0.5, 0.5, 7], kpl: [1, 1], kdl: [4, 4], km: 0.333}
  - {mass: 0.75, kpq: [8, 8, 6], kdq: [2, 2, 7], kpl: [1, 1], kdl: [0.1, 0.1], km: 0.333}
  - {mass: 1.5, kpq: [8, 8, 6], kdq: [2, 2, 7], kpl: [1, 1], kdl: [0.1, 0.1], km: 0.333}
