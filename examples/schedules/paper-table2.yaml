# The paper's gain schedule (Table 2), affine in the payload mass m (kg):
#   K_pq = diag(1, 1, 6), K_dq = diag(0.6(5 - m), 0.6(5 - m), 7),
#   K_pL = diag(16m/5, 16m/5), K_dL = diag(2m, 2m), k_m = 1/3.
# Certify it with: slung verify examples/schedules/paper-table2.yaml
# (at m = 0 the swing gains vanish and the undamped pendulum mode lambda = +-i sqrt(g/L) is
# left, so the certificate over 0-1.5 kg fails at m = 0 exactly; see docs/stability.md).
type: paper
