#pragma once

#include <Eigen/Dense>
#include <string>

#include "systems/framework/leaf_system.h"

namespace slung {

/// Parameters of DisturbanceEstimator (docs/disturbance.md gives the derivation and the
/// defaults).
struct DisturbanceEstimatorParameters {
  /// c, 1/s per axis (x, y, z): the adaptation rate of δ̂ against u_q.
  Eigen::Vector3d rate = Eigen::Vector3d(1.0, 1.0, 0.0);
  /// σ, 1/s per axis: leakage of δ̂ towards zero. The vertical axis needs σ_z > 0 whenever
  /// c_z > 0: a constant vertical force and a mass error are not separable in hover.
  Eigen::Vector3d leakage = Eigen::Vector3d(0.0, 0.0, 1.0);
  /// Bound on every component, |δ̂_i| ≤ a_max, m/s².
  double max_acceleration = 5.0;
  /// Adds input "freeze" (1): while its value is > 0.5 (rotors saturated) the estimate is held.
  bool freeze_input = false;
  /// Adds input "cable_taut" (1): while its value is < 0.5 (the cable is slack, in the air or
  /// with the payload on the ground) the estimate is held.
  bool cable_taut_input = false;
};

/// Adaptive estimate of the external disturbance as an acceleration, δ̂ ≈ g_q F_e (m/s²),
/// which the disturbance-adaptive law cancels in the position loop (docs/disturbance.md):
///   dδ̂_i/dt = −c_i u_q,i − σ_i δ̂_i,    |δ̂_i| ≤ a_max,
/// the Lyapunov update of the error system ë_p = u_q + (δ − δ̂) + …, run alongside the mass
/// estimate (69), which integrates the same u_q,z. The bound works like the mass estimate's
/// clamp: a component's derivative is zero at the bound when it points outward, and the output
/// is the clamped state. While "freeze" is set (rotors saturated) or "cable_taut" is clear (the
/// cable slack: u_q,z then says nothing about the forces on the vehicle) δ̂ is held.
///
/// Input "u_q" (3, m/s²), optionally "freeze" (1) and "cable_taut" (1). Output
/// "disturbance_estimate" (3, m/s²; no direct feedthrough). Continuous state: δ̂ (3), starting at
/// zero.
class DisturbanceEstimator final : public LeafSystem {
 public:
  /// Throws std::invalid_argument for a negative or non-finite rate or leakage, a vertical
  /// rate without vertical leakage, or a non-positive bound.
  explicit DisturbanceEstimator(const DisturbanceEstimatorParameters& parameters = {},
                                std::string name = "disturbance_estimator");

  const DisturbanceEstimatorParameters& parameters() const { return parameters_; }
  /// The rate law itself (allocation-free): dδ̂/dt at estimate `estimate` for `u_q`.
  Eigen::Vector3d EstimateRate(const Eigen::Vector3d& estimate, const Eigen::Vector3d& u_q,
                               bool frozen) const;

 private:
  void DoCalcTimeDerivatives(const Context& context,
                             Eigen::Ref<Eigen::VectorXd> derivatives) const override;
  std::string DoCheckInvariants(const Context& context) const override;
  void CalcEstimate(const Context& context, Eigen::VectorXd* out) const;

  DisturbanceEstimatorParameters parameters_;
  int uq_port_ = -1;
  int freeze_port_ = -1;
  int cable_taut_port_ = -1;
};

}  // namespace slung
