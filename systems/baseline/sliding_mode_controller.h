#pragma once

#include <Eigen/Dense>
#include <string>

#include "systems/controllers/parameter_adaptive_control_law.h"
#include "systems/framework/leaf_system.h"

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

/// Everything one evaluation of the sliding-mode law produces.
struct SlidingModeOutput {
  double thrust = 0.0;                                             // f = |F_d|, N
  Eigen::Matrix3d desired_attitude = Eigen::Matrix3d::Identity();  // R_d (eq. 52)
  Eigen::Vector3d force = Eigen::Vector3d::Zero();                 // F_d, N
  Eigen::Vector3d u_q = Eigen::Vector3d::Zero();                   // v: commanded ë_p, m/s²
  Eigen::Vector3d surface = Eigen::Vector3d::Zero();               // s, m/s
};

/// Sliding-mode position–swing controller: the paper's baseline (Sec. IV, garbled there; the
/// law slung uses is derived in docs/baseline.md) for the same plant model the var-param
/// controller uses, with the estimated payload mass m̂.
///
/// With the desired force F_d = (m_q I + m̂ p₁p₁ᵀ)(−ω_q + v) (eqs. 39–40, 50–51 with u_q + L[cβp₂,
/// p₃]u_L replaced by v) the model gives ë_p = v and γ̈ = ω_L + (1/L)[p₂ᵀ/cβ; p₃ᵀ](v + G + p̈_d),
/// so ṡ = M(γ) v + f(x) with M = I + (c₁/L)[p₃ᵀ; −p₂ᵀ/cβ; 0] (upper triangular). The law is
///   v = M⁻¹(−f − K ∘ sat(s/φ))   (equivalent control + saturated switching term),
/// then f = |F_d| and R_d from F_d and the heading b₁d as in eq. (52).
///
/// Inputs: "state" (19, SlungLoadState), "reference" (9: p_d, ṗ_d, p̈_d — the shaped
/// reference), "mass_estimate" (1, m̂, kg). Outputs, all direct feedthrough: "thrust" (1, N),
/// "desired_attitude" (9, R_d column-major), "u_q" (3, v in m/s², drives the MassEstimator as
/// the var-param u_q does), "force" (3, F_d, N), "surface" (3, s, m/s), and "packed" (19: the
/// single evaluation that the others slice).
class SlidingModeController final : public LeafSystem {
 public:
  using StateVector = Eigen::Matrix<double, 19, 1>;

  /// Throws std::invalid_argument for a non-positive m_q, L, g, K or φ, a zero heading or
  /// c₁ ≥ L (M singular at hover).
  SlidingModeController(const ControllerModel& model, const SlidingModeGains& gains,
                        std::string name = "position_controller");

  /// The law itself (allocation-free).
  void Compute(const StateVector& state, const ReferenceSample& reference, double mass_estimate,
               SlidingModeOutput* out) const;

  const SlidingModeGains& gains() const { return gains_; }
  const ControllerModel& model() const { return model_; }

 private:
  static constexpr int kThrust = 0;
  static constexpr int kAttitude = 1;
  static constexpr int kUq = 10;
  static constexpr int kForce = 13;
  static constexpr int kSurface = 16;
  static constexpr int kPackedSize = 19;

  void CalcPacked(const Context& context, Eigen::VectorXd* packed) const;
  void CalcThrust(const Context& context, Eigen::VectorXd* out) const;
  void CalcAttitude(const Context& context, Eigen::VectorXd* out) const;
  void CalcUq(const Context& context, Eigen::VectorXd* out) const;
  void CalcForce(const Context& context, Eigen::VectorXd* out) const;
  void CalcSurface(const Context& context, Eigen::VectorXd* out) const;
  const Eigen::VectorXd& Packed(const Context& context) const;

  ControllerModel model_;
  SlidingModeGains gains_;
  int state_port_ = -1;
  int reference_port_ = -1;
  int mass_port_ = -1;
  int packed_port_ = -1;
};

}  // namespace slung
