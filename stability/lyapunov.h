#pragma once

#include <Eigen/Dense>

namespace slung {

/// The solution of a continuous Lyapunov equation and the numbers a certificate reports.
struct LyapunovSolution {
  /// False when λ_i + λ_j ≈ 0 for some eigenvalues of A (e.g. an undamped mode), so the
  /// solution is not unique; P is then empty and the numbers below are NaN.
  bool unique = false;
  Eigen::MatrixXd p;            ///< symmetric P
  double min_eigenvalue = 0.0;  ///< λ_min(P): > 0 with Q > 0 iff A is Hurwitz
  double max_eigenvalue = 0.0;  ///< λ_max(P) = ‖P‖₂ when P > 0 (enters eq. 84)
  double residual_norm = 0.0;   ///< ‖AᵀP + PA + Q‖_F
};

/// Solves Aᵀ P + P A = −Q (eq. 81) by Bartels–Stewart: A = U T Uᵀ (Eigen::RealSchur),
/// Tᵀ X + X T = −Uᵀ Q U is solved block by block over the 1×1 and 2×2 diagonal blocks of the
/// quasi-triangular T (each a Sylvester equation of size ≤ 4), and P = U X Uᵀ. O(n³).
/// Throws std::invalid_argument unless A and Q are square, of one size, and Q is symmetric.
LyapunovSolution SolveContinuousLyapunov(const Eigen::MatrixXd& a, const Eigen::MatrixXd& q);

/// The same with Q = I, as in eq. (81).
LyapunovSolution SolveContinuousLyapunov(const Eigen::MatrixXd& a);

}  // namespace slung
