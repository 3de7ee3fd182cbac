#include "systems/plant/slung_load_dynamics.h"

#include <cmath>

namespace slung {

using Eigen::Vector3d;
using Eigen::Vector4d;

SlungLoadDynamics::SlungLoadDynamics(const SlungLoadParameters& parameters)
    : parameters_(parameters) {
  parameters_.Validate();
}

double SlungLoadDynamics::TotalEnergy(const SlungLoadParameters& parameters, const StateVector& x) {
  return MechanicalEnergy(parameters, Normalized(x));
}

double SlungLoadDynamics::MechanicalEnergy(const SlungLoadParameters& parameters,
                                           const StateVector& s) {
  const double mq = parameters.quadrotor_mass;
  const double mp = parameters.payload_mass;
  const double length = parameters.cable_length;
  const double g = parameters.gravity;
  const Vector3d p = s.segment<3>(SlungLoadState::kPosition);
  const Vector3d v = s.segment<3>(SlungLoadState::kVelocity);
  const Vector3d n = s.segment<3>(SlungLoadState::kCableDirection);
  const Vector3d n_dot = s.segment<3>(SlungLoadState::kCableRate);
  const Vector3d omega = s.segment<3>(SlungLoadState::kAngularVelocity);
  const Vector3d v_payload = v + length * n_dot;
  const double kinetic = 0.5 * mq * v.squaredNorm() + 0.5 * mp * v_payload.squaredNorm() +
                         0.5 * omega.dot(parameters.inertia_diagonal.cwiseProduct(omega));
  const double potential = mq * g * p.z() + mp * g * (p.z() + length * n.z());
  return kinetic + potential;
}

SlungLoadDynamics::StateVector SlungLoadDynamics::Normalized(const StateVector& x) {
  StateVector s = x;
  const Vector3d n = x.segment<3>(SlungLoadState::kCableDirection).normalized();
  const Vector3d n_dot = x.segment<3>(SlungLoadState::kCableRate);
  s.segment<3>(SlungLoadState::kCableDirection) = n;
  s.segment<3>(SlungLoadState::kCableRate) = n_dot - n.dot(n_dot) * n;
  s.segment<4>(SlungLoadState::kQuaternion).normalize();
  return s;
}

SlungLoadDynamics::SwingVector SlungLoadDynamics::SwingFromCable(const Vector3d& n_raw,
                                                                 const Vector3d& n_dot_raw) {
  const Vector3d n = n_raw.normalized();
  const Vector3d n_dot = n_dot_raw - n.dot(n_dot_raw) * n;
  const double cos_beta_sq = n.y() * n.y() + n.z() * n.z();
  // hypot/atan2 rather than cos(asin(.)) keep full accuracy near a horizontal cable.
  const double cos_beta = std::sqrt(cos_beta_sq);
  const double beta = std::atan2(n.x(), cos_beta);
  const double alpha = std::atan2(-n.y(), -n.z());
  const double sa = std::sin(alpha), ca = std::cos(alpha);
  const double sb = n.x();
  const Vector3d p3(-cos_beta, -sb * sa, -sb * ca);
  const double beta_dot = -p3.dot(n_dot);
  const double alpha_dot =
      cos_beta_sq > 0.0 ? (n.z() * n_dot.y() - n.y() * n_dot.z()) / cos_beta_sq : 0.0;
  return SwingVector(alpha, beta, alpha_dot, beta_dot);
}

void SlungLoadDynamics::CableFromSwing(const SwingVector& swing, Vector3d* n, Vector3d* n_dot) {
  const double sa = std::sin(swing[0]), ca = std::cos(swing[0]);
  const double sb = std::sin(swing[1]), cb = std::cos(swing[1]);
  const Vector3d p1(sb, -cb * sa, -cb * ca);
  const Vector3d p2(0.0, ca, -sa);
  const Vector3d p3(-cb, -sb * sa, -sb * ca);
  *n = p1;
  *n_dot = -cb * swing[2] * p2 - swing[3] * p3;
}

SlungLoadDynamics::StateVector SlungLoadDynamics::MakeState(const Vector3d& position,
                                                            const Vector3d& velocity,
                                                            const SwingVector& swing,
                                                            const Vector4d& quaternion_wxyz,
                                                            const Vector3d& angular_velocity) {
  StateVector x;
  Vector3d n, n_dot;
  CableFromSwing(swing, &n, &n_dot);
  x.segment<3>(SlungLoadState::kPosition) = position;
  x.segment<3>(SlungLoadState::kVelocity) = velocity;
  x.segment<3>(SlungLoadState::kCableDirection) = n;
  x.segment<3>(SlungLoadState::kCableRate) = n_dot;
  x.segment<4>(SlungLoadState::kQuaternion) = quaternion_wxyz.normalized();
  x.segment<3>(SlungLoadState::kAngularVelocity) = angular_velocity;
  return x;
}

}  // namespace slung
