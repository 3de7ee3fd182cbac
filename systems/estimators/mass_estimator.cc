#include "systems/estimators/mass_estimator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace slung {

MassEstimator::MassEstimator(const GainSchedule& schedule, const MassEstimatorOptions& options,
                             std::string name)
    : LeafSystem(std::move(name)), schedule_(schedule.Clone()), options_(options) {
  if (!(options_.max_estimate > 0.0) || !std::isfinite(options_.max_estimate)) {
    throw std::invalid_argument("MassEstimator: max_estimate must be positive and finite");
  }
  if (!(options_.initial_estimate >= 0.0) ||
      !(options_.initial_estimate <= options_.max_estimate)) {
    throw std::invalid_argument("MassEstimator: initial_estimate must be in [0, max_estimate]");
  }
  DeclareContinuousState(Eigen::VectorXd::Constant(1, options_.initial_estimate));
  uq_port_ = DeclareVectorInputPort("u_q", 3).index();
  if (options_.freeze_input) freeze_port_ = DeclareVectorInputPort("freeze", 1).index();
  if (options_.cable_taut_input) {
    cable_taut_port_ = DeclareVectorInputPort("cable_taut", 1).index();
  }
  DeclareVectorOutputPort("mass_estimate", 1, &MassEstimator::CalcEstimate, DirectFeedthrough::kNo);
}

double MassEstimator::EstimateRate(double m_hat, double u_qz, bool frozen) const {
  if (frozen) return 0.0;
  const double m = std::clamp(m_hat, 0.0, options_.max_estimate);
  const double rate = schedule_->Evaluate(m).km * u_qz;
  if ((m_hat <= 0.0 && rate < 0.0) || (m_hat >= options_.max_estimate && rate > 0.0)) return 0.0;
  return rate;
}

void MassEstimator::DoCalcTimeDerivatives(const Context& context,
                                          Eigen::Ref<Eigen::VectorXd> derivatives) const {
  const double m_hat = context.get_continuous_state()(0);
  const double u_qz = get_input_port(uq_port_).Eval(context)(2);
  const bool frozen =
      (freeze_port_ >= 0 && get_input_port(freeze_port_).Eval(context)(0) > 0.5) ||
      (cable_taut_port_ >= 0 && get_input_port(cable_taut_port_).Eval(context)(0) < 0.5);
  derivatives(0) = EstimateRate(m_hat, u_qz, frozen);
}

std::string MassEstimator::DoCheckInvariants(const Context& context) const {
  const double m_hat = context.get_continuous_state()(0);
  if (!std::isfinite(m_hat)) return "mass estimate is not finite";
  return {};
}

void MassEstimator::CalcEstimate(const Context& context, Eigen::VectorXd* out) const {
  (*out)(0) = std::clamp(context.get_continuous_state()(0), 0.0, options_.max_estimate);
}

}  // namespace slung
