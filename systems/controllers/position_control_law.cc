#include "systems/controllers/position_control_law.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace slung {

PositionControlLaw::PositionControlLaw(const ControllerModel& model, const char* law)
    : model_(model) {
  if (!(model_.quadrotor_mass > 0.0) || !(model_.cable_length > 0.0) || !(model_.gravity > 0.0) ||
      !std::isfinite(model_.quadrotor_mass) || !std::isfinite(model_.cable_length) ||
      !std::isfinite(model_.gravity)) {
    throw std::invalid_argument(std::string(law) +
                                ": quadrotor_mass, cable_length and gravity must be positive "
                                "and finite");
  }
  if (!(model_.heading.norm() > 0.0) || !model_.heading.allFinite()) {
    throw std::invalid_argument(std::string(law) + ": heading b1d must be nonzero");
  }
  model_.heading.normalize();
}

PositionControlLaw::~PositionControlLaw() = default;

PositionControlLaw::CableKinematics PositionControlLaw::Kinematics(const StateVector& x) {
  CableKinematics k;
  k.p = x.segment<3>(SlungLoadState::kPosition);
  k.v = x.segment<3>(SlungLoadState::kVelocity);
  const Eigen::Vector3d n_raw = x.segment<3>(SlungLoadState::kCableDirection);
  k.n = n_raw / n_raw.norm();
  const Eigen::Vector3d n_dot_raw = x.segment<3>(SlungLoadState::kCableRate);
  k.n_dot = n_dot_raw - k.n.dot(n_dot_raw) * k.n;
  return k;
}

Eigen::Vector4d PositionControlLaw::SwingFromCable(const Eigen::Vector3d& n,
                                                   const Eigen::Vector3d& n_dot) {
  const double beta = std::asin(std::clamp(n.x(), -1.0, 1.0));
  const double alpha = std::atan2(-n.y(), -n.z());
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  const double cb = std::cos(beta), sb = std::sin(beta);
  const Eigen::Vector3d p2(0.0, ca, -sa);
  const Eigen::Vector3d p3(-cb, -sb * sa, -sb * ca);
  // ṅ = −cβ α̇ p2 − β̇ p3 with p2 ⊥ p3.
  const double alpha_dot = -p2.dot(n_dot) / std::max(cb, 1e-9);
  const double beta_dot = -p3.dot(n_dot);
  return Eigen::Vector4d(alpha, beta, alpha_dot, beta_dot);
}

Eigen::Matrix3d PositionControlLaw::DesiredAttitude(const Eigen::Vector3d& force,
                                                    const Eigen::Vector3d& heading) {
  const double f = force.norm();
  const Eigen::Vector3d b3 = f > 1e-12 ? Eigen::Vector3d(force / f) : Eigen::Vector3d::UnitZ();
  Eigen::Vector3d b2 = b3.cross(heading);
  if (b2.norm() < 1e-9) {
    // Thrust along the heading (R_d undefined in eq. 52): use the coordinate axis least
    // aligned with b3 as the heading instead.
    int k;
    b3.cwiseAbs().minCoeff(&k);
    b2 = b3.cross(Eigen::Vector3d::Unit(k));
  }
  const double s = b2.norm();
  b2 /= s;
  Eigen::Matrix3d rd;
  rd.col(0) = b2.cross(b3);
  rd.col(1) = b2;
  rd.col(2) = b3;
  return rd;
}

}  // namespace slung
