#include "systems/controllers/parameter_adaptive_control_law.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace slung {

ParameterAdaptiveControlLaw::ParameterAdaptiveControlLaw(const ControllerModel& model,
                                                         const GainSchedule& schedule)
    : model_(model), schedule_(schedule.Clone()) {
  if (!(model_.quadrotor_mass > 0.0) || !(model_.cable_length > 0.0) || !(model_.gravity > 0.0) ||
      !std::isfinite(model_.quadrotor_mass) || !std::isfinite(model_.cable_length) ||
      !std::isfinite(model_.gravity)) {
    throw std::invalid_argument(
        "ParameterAdaptiveControlLaw: quadrotor_mass, cable_length and gravity must be positive "
        "and finite");
  }
  if (!(model_.heading.norm() > 0.0) || !model_.heading.allFinite()) {
    throw std::invalid_argument("ParameterAdaptiveControlLaw: heading b1d must be nonzero");
  }
  model_.heading.normalize();
}

ParameterAdaptiveControlLaw::ParameterAdaptiveControlLaw(const ParameterAdaptiveControlLaw& other)
    : model_(other.model_), schedule_(other.schedule_->Clone()) {}

Eigen::Vector4d ParameterAdaptiveControlLaw::SwingFromCable(const Eigen::Vector3d& n,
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

Eigen::Matrix3d ParameterAdaptiveControlLaw::DesiredAttitude(const Eigen::Vector3d& force,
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

void ParameterAdaptiveControlLaw::Compute(const StateVector& x, const ReferenceSample& ref,
                                          double mass_estimate, PositionControlOutput* out) const {
  const double mq = model_.quadrotor_mass;
  const double length = model_.cable_length;
  const double g = model_.gravity;
  const double m_hat = std::max(mass_estimate, 0.0);

  const Eigen::Vector3d p = x.segment<3>(SlungLoadState::kPosition);
  const Eigen::Vector3d v = x.segment<3>(SlungLoadState::kVelocity);
  const Eigen::Vector3d n_raw = x.segment<3>(SlungLoadState::kCableDirection);
  const Eigen::Vector3d n = n_raw / n_raw.norm();
  const Eigen::Vector3d n_dot_raw = x.segment<3>(SlungLoadState::kCableRate);
  const Eigen::Vector3d n_dot = n_dot_raw - n.dot(n_dot_raw) * n;

  const PositionGains k = schedule_->Evaluate(m_hat);
  const Eigen::Vector4d swing = SwingFromCable(n, n_dot);
  const double alpha = swing(0), beta = swing(1);
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  const double cb = std::cos(beta), sb = std::sin(beta);
  const Eigen::Vector3d p2(0.0, ca, -sa);
  const Eigen::Vector3d p3(-cb, -sb * sa, -sb * ca);

  const Eigen::Vector3d e_p = p - ref.position;
  const Eigen::Vector3d e_v = v - ref.velocity;
  const Eigen::Vector3d u_q = -k.kpq.cwiseProduct(e_p) - k.kdq.cwiseProduct(e_v);
  const Eigen::Vector2d u_l =
      -k.kpl.cwiseProduct(swing.head<2>()) - k.kdl.cwiseProduct(swing.tail<2>());

  const Eigen::Vector3d gravity(0.0, 0.0, g);
  const Eigen::Vector3d omega_q =
      (m_hat * length * n_dot.squaredNorm() / (mq + m_hat)) * n - gravity - ref.acceleration;
  const Eigen::Vector3d a = -omega_q + u_q + length * (cb * p2 * u_l(0) + p3 * u_l(1));
  const Eigen::Vector3d force = mq * a + m_hat * n.dot(a) * n;

  out->force = force;
  out->thrust = force.norm();
  out->desired_attitude = DesiredAttitude(force, model_.heading);
  out->u_q = u_q;
  out->u_l = u_l;
  out->swing = swing;
  out->gains = k;
}

}  // namespace slung
