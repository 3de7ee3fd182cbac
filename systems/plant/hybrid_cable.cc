#include "systems/plant/hybrid_cable.h"

namespace slung {

using Eigen::Vector3d;

HybridCable::Impact HybridCable::ApplyImpact(const SlungLoadParameters& parameters,
                                             double restitution, StateVector* x) {
  const double mq = parameters.quadrotor_mass;
  const double mp = parameters.payload_mass;
  const double length = parameters.cable_length;
  const Vector3d n = x->segment<3>(SlungLoadState::kCableDirection).normalized();
  const Vector3d v_relative = length * x->segment<3>(SlungLoadState::kCableRate);
  const double v_r = n.dot(v_relative);
  const double mu = mq * mp / (mq + mp);
  const double impulse = (1.0 + restitution) * mu * v_r;
  // The payload gets −J n, the vehicle +J n; ṡ = (v_l − v_q)/L changes by −J n (1/m_p + 1/m_q)/L.
  x->segment<3>(SlungLoadState::kVelocity) += (impulse / mq) * n;
  x->segment<3>(SlungLoadState::kCableRate) -= (impulse / mu / length) * n;
  return {v_r, impulse, 0.5 * mu * (1.0 - restitution * restitution) * v_r * v_r};
}

HybridCable::StateVector HybridCable::DirectionView(const StateVector& x) {
  StateVector view = x;
  const Vector3d s = x.segment<3>(SlungLoadState::kCableDirection);
  const double distance = s.norm();
  const Vector3d n = s / distance;
  const Vector3d s_dot = x.segment<3>(SlungLoadState::kCableRate);
  view.segment<3>(SlungLoadState::kCableDirection) = n;
  view.segment<3>(SlungLoadState::kCableRate) = (s_dot - n.dot(s_dot) * n) / distance;
  view.segment<4>(SlungLoadState::kQuaternion).normalize();
  return view;
}

}  // namespace slung
