#include "systems/sensors/state_sensor.h"

#include <cmath>
#include <stdexcept>

#include "systems/math/counter_random.h"
#include "systems/math/so3.h"
#include "systems/plant/slung_load_dynamics.h"
#include "systems/plant/slung_load_state.h"

namespace slung {
namespace {

using Eigen::Vector3d;
using Eigen::Vector4d;
constexpr int kSize = SlungLoadState::kSize;
constexpr int kIndex = kSize;  // discrete state entry holding the next sample index

void CheckStd(double value, const char* field) {
  if (!(value >= 0.0) || !std::isfinite(value)) {
    throw std::invalid_argument(std::string("state sensor: ") + field + " must be >= 0 and finite");
  }
}

}  // namespace

void StateSensorParameters::Validate() const {
  if (!(sample_period > 0.0) || !std::isfinite(sample_period)) {
    throw std::invalid_argument("state sensor: sample_period must be > 0 and finite");
  }
  CheckStd(position_std, "position_std");
  CheckStd(velocity_std, "velocity_std");
  CheckStd(attitude_std, "attitude_std");
  CheckStd(angular_velocity_std, "angular_velocity_std");
  CheckStd(swing_angle_std, "swing_angle_std");
  CheckStd(swing_rate_std, "swing_rate_std");
}

StateSensor::StateSensor(const StateSensorParameters& parameters,
                         const std::optional<Eigen::VectorXd>& initial_value, std::string name)
    : LeafSystem(std::move(name)), parameters_(parameters) {
  parameters_.Validate();
  Eigen::VectorXd state(kSize + 1);
  if (initial_value) {
    if (initial_value->size() != kSize || !initial_value->allFinite()) {
      throw std::invalid_argument("state sensor: the initial value must have 19 finite entries");
    }
    state.head(kSize) = *initial_value;
  } else {
    state.head(kSize) = SlungLoadDynamics::MakeState(Vector3d::Zero(), Vector3d::Zero(),
                                                     SlungLoadDynamics::SwingVector::Zero());
  }
  state[kIndex] = 0.0;
  DeclareVectorInputPort("state", kSize);
  DeclareDiscreteState(state);
  DeclareVectorOutputPort("measured_state", kSize, &StateSensor::CalcMeasuredState,
                          DirectFeedthrough::kNo);
  DeclarePeriodicDiscreteUpdateEvent(parameters_.sample_period, 0.0, &StateSensor::Sample);
}

void StateSensor::Sample(const Context& context, Eigen::VectorXd* next) const {
  const Eigen::VectorXd& x = state_input().Eval(context);
  const StateSensorParameters& p = parameters_;
  const uint64_t k = static_cast<uint64_t>((*next)[kIndex]);
  const uint64_t seed = p.seed;
  // Channel of state-order noise component i (systems/math/counter_random.h).
  auto nu = [seed, k](int i) {
    return CounterNormal(seed, CounterRandomChannel::kStateSensorFirst + i, k);
  };
  auto y = next->head<kSize>();
  y = x;
  for (int i = 0; i < 3; ++i) {
    if (p.position_std > 0.0) y[SlungLoadState::kPosition + i] += p.position_std * nu(i);
    if (p.velocity_std > 0.0) y[SlungLoadState::kVelocity + i] += p.velocity_std * nu(3 + i);
    if (p.angular_velocity_std > 0.0) {
      y[SlungLoadState::kAngularVelocity + i] += p.angular_velocity_std * nu(9 + i);
    }
  }
  if (p.attitude_std > 0.0) {
    const Vector4d q = x.segment<4>(SlungLoadState::kQuaternion).normalized();
    const Vector3d error(nu(6), nu(7), nu(8));
    y.segment<4>(SlungLoadState::kQuaternion) =
        QuaternionProduct(q, QuaternionExp(p.attitude_std * error));
  }
  if (p.swing_angle_std > 0.0 || p.swing_rate_std > 0.0) {
    SlungLoadDynamics::SwingVector swing = SlungLoadDynamics::SwingFromCable(
        x.segment<3>(SlungLoadState::kCableDirection), x.segment<3>(SlungLoadState::kCableRate));
    swing[0] += p.swing_angle_std * nu(12);
    swing[1] += p.swing_angle_std * nu(13);
    swing[2] += p.swing_rate_std * nu(14);
    swing[3] += p.swing_rate_std * nu(15);
    Vector3d n, n_dot;
    SlungLoadDynamics::CableFromSwing(swing, &n, &n_dot);
    y.segment<3>(SlungLoadState::kCableDirection) = n;
    y.segment<3>(SlungLoadState::kCableRate) = n_dot;
  }
  (*next)[kIndex] = static_cast<double>(k + 1);
}

void StateSensor::CalcMeasuredState(const Context& context, Eigen::VectorXd* value) const {
  *value = context.get_discrete_state().head<kSize>();
}

}  // namespace slung
