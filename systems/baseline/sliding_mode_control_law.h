#pragma once

#include <Eigen/Dense>
#include <memory>

#include "systems/controllers/position_control_law.h"

namespace slung {

/// Coefficients of the sliding-mode position–swing law (docs/baseline.md §2).
///
/// Surfaces, with e = p_q − p_d (shaped reference), the lag angles θ = (β, −α) and
/// s = (s_x, s_y, s_z):
///   s_x = ė_x + λ_h e_x + c₁ θ̇_x + c₀ θ_x,   s_y = ė_y + λ_h e_y + c₁ θ̇_y + c₀ θ_y,
///   s_z = ė_z + λ_z e_z,
/// and the reaching law ṡ = −K ∘ sat(s/φ) (boundary layer φ instead of sign(s)).
struct SlidingModeGains {
  double lambda_horizontal = 1.0;                                   // λ_h, 1/s
  double swing_rate = 0.0;                                          // c₁, m
  double swing_angle = 0.0;                                         // c₀, m/s
  double lambda_vertical = 2.0;                                     // λ_z, 1/s
  Eigen::Vector3d switching_gain = Eigen::Vector3d::Constant(1.0);  // K, m/s²
  Eigen::Vector3d boundary_layer = Eigen::Vector3d::Constant(0.5);  // φ, m/s
};

/// The sliding-mode position–swing law: the paper's baseline (Sec. IV, garbled there; the law
/// slung uses is derived in docs/baseline.md) for the same plant model the var-param law uses,
/// with the estimated payload mass m̂.
///
/// With the desired force F_d = (m_q I + m̂ p₁p₁ᵀ)(−ω_q + v) (eqs. 39–40, 50–51 with u_q + L[cβp₂,
/// p₃]u_L replaced by v) the model gives ë_p = v and γ̈ = ω_L + (1/L)[p₂ᵀ/cβ; p₃ᵀ](v + G + p̈_d),
/// so ṡ = M(γ) v + f(x) with M = I + (c₁/L)[p₃ᵀ; −p₂ᵀ/cβ; 0] (upper triangular). The law is
///   v = M⁻¹(−f − K ∘ sat(s/φ))   (equivalent control + saturated switching term),
/// then f = |F_d| and R_d from F_d and the heading b₁d as in eq. (52). Its u_q is v.
class SlidingModeControlLaw final : public PositionControlLaw {
 public:
  /// Throws std::invalid_argument for a non-positive m_q, L, g, K or φ, a zero heading or
  /// c₁ ≥ L (M singular at hover).
  SlidingModeControlLaw(const ControllerModel& model, const SlidingModeGains& gains);

  /// Fills thrust, desired_attitude, force, u_q (= v), swing and surface.
  void Compute(const StateVector& state, const ReferenceSample& reference, double mass_estimate,
               PositionControlOutput* out) const override;
  std::unique_ptr<PositionControlLaw> Clone() const override;

  const SlidingModeGains& gains() const { return gains_; }

 private:
  SlidingModeGains gains_;
};

}  // namespace slung
