#pragma once

#include <Eigen/Dense>

#include "systems/baseline/sliding_mode_control_law.h"
#include "systems/controllers/gain_schedule.h"

namespace slung {

/// The closed-loop poles from which the sliding-mode gains follow (docs/baseline.md §3).
///
/// Inside the boundary layer the SMC is linear; with the exact model each horizontal axis then
/// has the characteristic polynomial (p + κ_h)(p + ω_p)(p² + 2ζ_s ω_s p + ω_s²) — the reaching
/// pole times the sliding motion on s = 0 — and the vertical axis (p + κ_z)(p + λ_z).
struct SlidingModeDesign {
  double position_bandwidth = 0.5;        // ω_p, rad/s: sliding position pole
  double swing_frequency = 3.13;          // ω_s, rad/s: sliding swing mode
  double swing_damping = 0.2;             // ζ_s ∈ [0, 1)
  double horizontal_reaching_rate = 2.5;  // κ_h = K/φ, 1/s
  double vertical_bandwidth = 1.0;        // λ_z, rad/s
  double vertical_reaching_rate = 6.0;    // κ_z = K_z/φ_z, 1/s
  Eigen::Vector3d switching_gain = Eigen::Vector3d(1.0, 1.0, 5.0);  // K, m/s²
};

/// Surface coefficients for `design` in closed form: with the sliding cubic
/// p³ + a₂p² + a₁p + a₀ = (p + ω_p)(p² + 2ζ_sω_s p + ω_s²), the sliding motion of
/// s = ė + λe + c₁θ̇ + c₀θ on the plant ë = v, θ̈ = −(g/L)θ − v/L has the characteristic
/// polynomial (L − c₁)p³ + (Lλ − c₀)p² + g p + gλ, so
///   c₁ = L − g/a₁,  λ = a₀/a₁,  c₀ = Lλ − a₂ g/a₁;   φ = K/κ.
/// Throws std::invalid_argument for non-positive rates or K, ζ_s outside [0, 1), bad L or g.
SlidingModeGains DesignSlidingModeGains(const SlidingModeDesign& design, double cable_length,
                                        double gravity);

/// The characteristic polynomial of one horizontal axis of the var-param closed loop
/// linearised at hover (eqs. 55–56 with 67–68, exact model), x–β with the x and β gains:
///   p⁴ + (k_dq + k_dL)p³ + (k_pq + k_pL + g/L)p² + k_dq (g/L) p + k_pq g/L,
/// coefficients highest power first.
Eigen::Matrix<double, 5, 1> VarParamHorizontalPolynomial(const PositionGains& gains,
                                                         double cable_length, double gravity);

/// The SMC's in-layer horizontal polynomial (p + κ_h)(p + ω_p)(p² + 2ζ_sω_s p + ω_s²),
/// highest power first.
Eigen::Matrix<double, 5, 1> SmcHorizontalPolynomial(const SlidingModeDesign& design);

/// The design whose linearised closed loop at hover equals the var-param controller's with
/// `gains` (Table 2 at some payload mass): the var-param's horizontal quartic has one
/// complex pair (the swing mode → ω_s, ζ_s) and two real roots, the slower giving the sliding
/// pole ω_p and the faster the reaching rate κ_h; the vertical p² + k_dq,z p + k_pq,z gives
/// λ_z (slower root) and κ_z (faster; both √k_pq,z if the roots are complex). The switching
/// gains are not part of the linearisation and are taken from `switching_gain`.
/// Throws std::invalid_argument if the var-param loop is not stable or has no swing pair.
SlidingModeDesign MatchVarParamAtHover(const PositionGains& gains, double cable_length,
                                       double gravity, const Eigen::Vector3d& switching_gain);

}  // namespace slung
