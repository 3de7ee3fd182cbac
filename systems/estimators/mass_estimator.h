#pragma once

#include <memory>
#include <string>

#include "systems/controllers/gain_schedule.h"
#include "systems/framework/leaf_system.h"

namespace slung {

/// Options of MassEstimator.
struct MassEstimatorOptions {
  double initial_estimate = 0.0;  // m̂(0), kg (the paper does not give one)
  double max_estimate = 2.0;      // m_max, kg: upper clamp
  /// Adds input "freeze" (1): while its value is > 0.5 the estimate is held.
  bool freeze_input = false;
  /// Adds input "cable_taut" (1): while its value is < 0.5 (the cable is slack, the payload
  /// exerts no force) the estimate is held.
  bool cable_taut_input = false;
};

/// Payload-mass adaptation (eq. 69 with the sign corrected; docs/controllers.md):
///   dm̂/dt = +k_m(m̂) u_q,z,    m̂ ∈ [0, m_max],
/// where u_q,z is the vertical position-control acceleration (eq. 67) and k_m comes from the
/// same gain schedule as the controller, evaluated at the current estimate. With e_p = p_q − p_d
/// and z up, an underestimated payload makes the vehicle sag (e_z < 0, u_q,z > 0), so m̂ must
/// rise: the printed −k_m u_q(3) makes the z loop + estimator unstable (constant term of its
/// characteristic cubic negative), +k_m u_q(3) makes it Hurwitz for Table 2's gains.
/// The clamp: the derivative is zero at a bound when it would push outward, and the output is
/// the state clamped to the interval (integration can step marginally across a bound).
///
/// Input "u_q" (3, m/s²), optionally "freeze" (1) and "cable_taut" (1). Output "mass_estimate" (1,
/// kg; no direct feedthrough). Continuous state: m̂ (1).
class MassEstimator final : public LeafSystem {
 public:
  MassEstimator(const GainSchedule& schedule, const MassEstimatorOptions& options = {},
                std::string name = "mass_estimator");

  const MassEstimatorOptions& options() const { return options_; }
  /// The rate law itself (allocation-free): dm̂/dt at estimate `m_hat` for `u_qz`.
  double EstimateRate(double m_hat, double u_qz, bool frozen) const;

 private:
  void DoCalcTimeDerivatives(const Context& context,
                             Eigen::Ref<Eigen::VectorXd> derivatives) const override;
  std::string DoCheckInvariants(const Context& context) const override;
  void CalcEstimate(const Context& context, Eigen::VectorXd* out) const;

  std::unique_ptr<GainSchedule> schedule_;
  MassEstimatorOptions options_;
  int uq_port_ = -1;
  int freeze_port_ = -1;
  int cable_taut_port_ = -1;
};

}  // namespace slung
