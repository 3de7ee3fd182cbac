#pragma once

#include <Eigen/Dense>
#include <string>

#include "systems/framework/leaf_system.h"

namespace slung {

/// Attitude gains (not given in the paper). Diagonals of K_R (N·m/rad) and K_Ω (N·m·s/rad).
struct AttitudeGains {
  Eigen::Vector3d kr = Eigen::Vector3d::Zero();
  Eigen::Vector3d komega = Eigen::Vector3d::Zero();

  /// The default design (docs/controllers.md): one scalar k_R = J_xx ω_n² on all axes (so
  /// V = ½ΩᵀJΩ + ½k_R θ² is an exact Lyapunov function of the large-angle loop), roll/pitch
  /// natural frequency ω_n, and K_Ω,i = 2ζ√(k_R J_i) for damping ratio ζ on every axis.
  static AttitudeGains FromBandwidth(const Eigen::Vector3d& inertia_diagonal,
                                     double natural_frequency = 30.0, double damping_ratio = 0.9);
};

/// Options of GeometricAttitudeController.
struct GeometricAttitudeControllerOptions {
  /// J, kg·m² (the paper's quadrotor).
  Eigen::Vector3d inertia_diagonal = Eigen::Vector3d(11.9e-3, 11.9e-3, 20.8e-3);
  /// Default: AttitudeGains::FromBandwidth(inertia_diagonal).
  bool use_default_gains = true;
  AttitudeGains gains;
  /// Adds input "desired_rates" (6: Ω_d, Ω̇_d in the desired body frame, rad/s and rad/s²).
  /// Without it Ω_d = Ω̇_d = 0.
  bool desired_rates_input = false;
};

/// Geometric attitude tracking on SO(3) (eq. 16–21, in Lee et al.'s one-frame form):
///   R_e = Rᵀ R_d,  e_R = log(R_e)^∨ (the true logarithm, θ ∈ [0, π]),  e_Ω = R_e Ω_d − Ω,
///   τ = K_R e_R + K_Ω e_Ω + Ω × JΩ − J(Ω̂ R_e Ω_d − R_e Ω̇_d),
/// which gives J ė_Ω = −K_R e_R − K_Ω e_Ω exactly (eq. 24). The printed (19) subtracts Ω_d and Ω
/// in different frames and (21) lacks the −J Ω̂ R_e Ω_d term; both vanish when Ω_d = 0.
///
/// Inputs: "state" (19, SlungLoadState: uses the quaternion and Ω), "desired_attitude"
/// (9, R_d column-major), optionally "desired_rates" (6). Output: "torque" (3, N·m, body frame,
/// direct feedthrough).
class GeometricAttitudeController final : public LeafSystem {
 public:
  explicit GeometricAttitudeController(const GeometricAttitudeControllerOptions& options = {},
                                       std::string name = "attitude_controller");

  /// The control law, allocation-free. `r` and `omega`: attitude (body to inertial) and body
  /// rates; `rd`, `omega_d`, `omega_d_dot`: desired attitude and its body rates.
  static Eigen::Vector3d ComputeTorque(const AttitudeGains& gains,
                                       const Eigen::Vector3d& inertia_diagonal,
                                       const Eigen::Matrix3d& r, const Eigen::Vector3d& omega,
                                       const Eigen::Matrix3d& rd, const Eigen::Vector3d& omega_d,
                                       const Eigen::Vector3d& omega_d_dot);

  const AttitudeGains& gains() const { return gains_; }
  const Eigen::Vector3d& inertia_diagonal() const { return inertia_; }

 private:
  void CalcTorque(const Context& context, Eigen::VectorXd* torque) const;

  AttitudeGains gains_;
  Eigen::Vector3d inertia_;
  int state_port_ = -1;
  int attitude_port_ = -1;
  int rates_port_ = -1;
};

}  // namespace slung
