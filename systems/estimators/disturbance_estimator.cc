#include "systems/estimators/disturbance_estimator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace slung {

DisturbanceEstimator::DisturbanceEstimator(const DisturbanceEstimatorParameters& parameters,
                                           std::string name)
    : LeafSystem(std::move(name)), parameters_(parameters) {
  const auto& p = parameters_;
  if (!p.rate.allFinite() || (p.rate.array() < 0.0).any()) {
    throw std::invalid_argument("DisturbanceEstimator: rate must be finite and >= 0");
  }
  if (!p.leakage.allFinite() || (p.leakage.array() < 0.0).any()) {
    throw std::invalid_argument("DisturbanceEstimator: leakage must be finite and >= 0");
  }
  if (p.rate.z() > 0.0 && !(p.leakage.z() > 0.0)) {
    throw std::invalid_argument(
        "DisturbanceEstimator: a vertical rate needs a positive vertical leakage (a vertical "
        "force and a mass error are not separable in hover)");
  }
  if (!(p.max_acceleration > 0.0) || !std::isfinite(p.max_acceleration)) {
    throw std::invalid_argument("DisturbanceEstimator: max_acceleration must be positive");
  }
  DeclareContinuousState(Eigen::VectorXd::Zero(3));
  uq_port_ = DeclareVectorInputPort("u_q", 3).index();
  if (p.freeze_input) freeze_port_ = DeclareVectorInputPort("freeze", 1).index();
  if (p.cable_taut_input) cable_taut_port_ = DeclareVectorInputPort("cable_taut", 1).index();
  DeclareVectorOutputPort("disturbance_estimate", 3, &DisturbanceEstimator::CalcEstimate,
                          DirectFeedthrough::kNo);
}

Eigen::Vector3d DisturbanceEstimator::EstimateRate(const Eigen::Vector3d& estimate,
                                                   const Eigen::Vector3d& u_q, bool frozen) const {
  Eigen::Vector3d rate = Eigen::Vector3d::Zero();
  if (frozen) return rate;
  const double bound = parameters_.max_acceleration;
  for (int i = 0; i < 3; ++i) {
    const double d = std::clamp(estimate(i), -bound, bound);
    const double r = -parameters_.rate(i) * u_q(i) - parameters_.leakage(i) * d;
    const bool outward = (estimate(i) >= bound && r > 0.0) || (estimate(i) <= -bound && r < 0.0);
    rate(i) = outward ? 0.0 : r;
  }
  return rate;
}

void DisturbanceEstimator::DoCalcTimeDerivatives(const Context& context,
                                                 Eigen::Ref<Eigen::VectorXd> derivatives) const {
  const Eigen::Vector3d estimate = context.get_continuous_state().head<3>();
  const Eigen::Vector3d u_q = get_input_port(uq_port_).Eval(context).head<3>();
  const bool saturated = freeze_port_ >= 0 && get_input_port(freeze_port_).Eval(context)(0) > 0.5;
  const bool slack =
      cable_taut_port_ >= 0 && get_input_port(cable_taut_port_).Eval(context)(0) < 0.5;
  const bool frozen = saturated || slack;
  derivatives.head<3>() = EstimateRate(estimate, u_q, frozen);
}

std::string DisturbanceEstimator::DoCheckInvariants(const Context& context) const {
  if (!context.get_continuous_state().allFinite()) return "disturbance estimate is not finite";
  return {};
}

void DisturbanceEstimator::CalcEstimate(const Context& context, Eigen::VectorXd* out) const {
  const double bound = parameters_.max_acceleration;
  *out = context.get_continuous_state().cwiseMax(-bound).cwiseMin(bound);
}

}  // namespace slung
