#include "systems/controllers/parameter_adaptive_control_law.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace slung {

ParameterAdaptiveControlLaw::ParameterAdaptiveControlLaw(const ControllerModel& model,
                                                         const GainSchedule& schedule)
    : PositionControlLaw(model, "ParameterAdaptiveControlLaw"), schedule_(schedule.Clone()) {}

ParameterAdaptiveControlLaw::ParameterAdaptiveControlLaw(const ParameterAdaptiveControlLaw& other)
    : PositionControlLaw(other), schedule_(other.schedule_->Clone()) {}

std::unique_ptr<PositionControlLaw> ParameterAdaptiveControlLaw::Clone() const {
  return std::make_unique<ParameterAdaptiveControlLaw>(*this);
}

void ParameterAdaptiveControlLaw::Compute(const StateVector& x, const ReferenceSample& ref,
                                          double mass_estimate, PositionControlOutput* out) const {
  const double mq = model_.quadrotor_mass;
  const double length = model_.cable_length;
  const double g = model_.gravity;
  const double m_hat = std::max(mass_estimate, 0.0);

  const auto [p, v, n, n_dot] = Kinematics(x);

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
