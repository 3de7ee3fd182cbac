# A schedule that is NOT stable over its whole range, for testing `slung verify` (exit 4).
# The heavy-payload knot has a stiff, weakly damped position loop (K_pq = 6, K_dq = 0.5) with
# swing damping but no swing stiffness (K_pL = 0, K_dL = 2). For the swing block
#   lambda^4 + (d + d_L) lambda^3 + (k + k_L + g/L) lambda^2 + (g/L) d lambda + (g/L) k
# the third Routh-Hurwitz condition a3 a2 a1 - a1^2 - a3^2 a0 > 0 reduces to
#   d (d + d_L) k_L + d d_L g/L - (d + d_L) k d_L > 0,
# which is 0 + 9.81 - 30 < 0 here: two eigenvalues in the right half plane. The light knots
# are stable, so the certificate fails only above some mass inside (0.75, 1.5) kg.
type: knots
interpolation: linear
knots:
  - {mass: 0.0, kpq: [1, 1, 6], kdq: [3, 3, 7], kpl: [1, 1], kdl: [1, 1], km: 0.333}
  - {mass: 0.75, kpq: [1, 1, 6], kdq: [2.5, 2.5, 7], kpl: [2.4, 2.4], kdl: [1.5, 1.5], km: 0.333}
  - {mass: 1.5, kpq: [6, 6, 6], kdq: [0.5, 0.5, 7], kpl: [0, 0], kdl: [2, 2], km: 0.333}
