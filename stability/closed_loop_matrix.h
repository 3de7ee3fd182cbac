#pragma once

#include <Eigen/Dense>

#include "systems/controllers/gain_schedule.h"

namespace slung {

/// Layout of the linear closed-loop state q2 = [e_p, ė_p, γ, γ̇] of eq. (70), with
/// e_p = p_q − p_d (m, z up) and γ = (α, β) the swing angles of eq. (2) (rad).
struct ClosedLoopState {
  static constexpr int kPositionError = 0;
  static constexpr int kVelocityError = 3;
  static constexpr int kSwingAngle = 6;
  static constexpr int kSwingRate = 8;
  static constexpr int kSize = 10;
};

using Matrix10d = Eigen::Matrix<double, ClosedLoopState::kSize, ClosedLoopState::kSize>;

/// Coefficients of the monic quartic λ⁴ + a3 λ³ + a2 λ² + a1 λ + a0.
struct QuarticCoefficients {
  double a3 = 0.0;
  double a2 = 0.0;
  double a1 = 0.0;
  double a0 = 0.0;
};

/// Coefficients of the monic quadratic λ² + a1 λ + a0.
struct QuadraticCoefficients {
  double a1 = 0.0;
  double a0 = 0.0;
};

/// The gains that act in one swing block: the position axis (x or y) and the swing angle
/// (β or α) it is coupled to.
struct SwingBlockGains {
  double kp_position = 0.0;  ///< K_pq on the position axis, 1/s²
  double kd_position = 0.0;  ///< K_dq on the position axis, 1/s
  double kp_swing = 0.0;     ///< K_pL on the swing angle, 1/s²
  double kd_swing = 0.0;     ///< K_dL on the swing angle, 1/s
};

/// x couples to β (e3 = [−1, 0, 0]ᵀ): K_pq(0), K_dq(0), K_pL(1), K_dL(1).
SwingBlockGains XBetaGains(const PositionGains& gains);
/// y couples to α (e2 = [0, 1, 0]ᵀ): K_pq(1), K_dq(1), K_pL(0), K_dL(0).
SwingBlockGains YAlphaGains(const PositionGains& gains);

/// The linearised closed loop A2 of eq. (70), derived from (55)–(56) with (67)–(68):
///   ë_p = u_q + L E u_L,   γ̈ = u_L − (g/L) γ + (1/L) Eᵀ u_q,   E = [e2 e3],
///   u_q = −K_pq e_p − K_dq ė_p,   u_L = −K_pL γ − K_dL γ̇,
/// so the coupling blocks are −L E K_pL, −L E K_dL, −Eᵀ K_pq / L, −Eᵀ K_dq / L (the printed
/// (71) has + signs; see PrintedClosedLoopMatrix). State layout ClosedLoopState; L in m, g in m/s².
Matrix10d ClosedLoopMatrix(const PositionGains& gains, double cable_length, double gravity);

/// The matrix exactly as printed in eq. (71) (coupling blocks +L E K_pL, +L E K_dL,
/// +Eᵀ K_pq / L, +Eᵀ K_dq / L). It equals S A2 S with S = diag(I3, I3, −I2, −I2), i.e. A2 in
/// the coordinates (e_p, ė_p, −γ, −γ̇), so it has the same eigenvalues.
Matrix10d PrintedClosedLoopMatrix(const PositionGains& gains, double cable_length, double gravity);

/// The x–β block of A2 on the state (e_x, ė_x, β, β̇).
Eigen::Matrix4d XBetaBlock(const PositionGains& gains, double cable_length, double gravity);
/// The y–α block of A2 on the state (e_y, ė_y, α, α̇).
Eigen::Matrix4d YAlphaBlock(const PositionGains& gains, double cable_length, double gravity);
/// The z block of A2 on the state (e_z, ė_z).
Eigen::Matrix2d VerticalBlock(const PositionGains& gains);

/// One swing block on the state (e, ė, θ, θ̇) (position axis, its swing angle):
///   ë = −k e − d ė − σ L (k_L θ + d_L θ̇) + σ s θ,
///   θ̈ = −(k_L + w) θ − d_L θ̇ − (σ / L)(k e + d ė),
/// with σ = `sign` the position entry of the E column (−1 for x–β since e3 = −e_x, +1 for y–α
/// since e2 = e_y), w = `swing_stiffness` (1/s²) and s = `extra_coupling` (m/s²). A2 has
/// w = g/L and s = 0; a wrong mass estimate changes both (stability/augmented_closed_loop.h).
Eigen::Matrix4d SwingBlock(const SwingBlockGains& gains, double sign, double cable_length,
                           double swing_stiffness, double extra_coupling);

/// det(λI − A) of SwingBlock in closed form (docs/stability.md), independent of σ:
///   λ⁴ + (d + d_L) λ³ + (k + k_L + w) λ² + (w + s/L) d λ + (w + s/L) k.
/// For A2 (w = g/L, s = 0): λ⁴ + (d + d_L) λ³ + (k + k_L + g/L) λ² + (g/L) d λ + (g/L) k.
QuarticCoefficients SwingBlockCharacteristicPolynomial(const SwingBlockGains& gains,
                                                       double cable_length, double swing_stiffness,
                                                       double extra_coupling);

/// det(λI − A) of the x–β block of A2.
QuarticCoefficients XBetaCharacteristicPolynomial(const PositionGains& gains, double cable_length,
                                                  double gravity);
/// det(λI − A) of the y–α block of A2.
QuarticCoefficients YAlphaCharacteristicPolynomial(const PositionGains& gains, double cable_length,
                                                   double gravity);
/// det(λI − A) of the z block: λ² + K_dq,z λ + K_pq,z.
QuadraticCoefficients VerticalCharacteristicPolynomial(const PositionGains& gains);

/// Largest real part of the eigenvalues of `a` (the spectral abscissa), 1/s.
double SpectralAbscissa(const Eigen::MatrixXd& a);

}  // namespace slung
