#include "systems/controllers/disturbance_adaptive_control_law.h"

#include <algorithm>
#include <cmath>

namespace slung {

DisturbanceAdaptiveControlLaw::DisturbanceAdaptiveControlLaw(
    const ControllerModel& model, const GainSchedule& schedule,
    const DisturbanceCompensation& compensation)
    : PositionControlLaw(model, "DisturbanceAdaptiveControlLaw"),
      nominal_(model, schedule),
      compensation_(compensation) {}

std::unique_ptr<PositionControlLaw> DisturbanceAdaptiveControlLaw::Clone() const {
  return std::make_unique<DisturbanceAdaptiveControlLaw>(*this);
}

void DisturbanceAdaptiveControlLaw::Compute(const StateVector& x, const ReferenceSample& ref,
                                            double mass_estimate,
                                            PositionControlOutput* out) const {
  ComputeWithDisturbance(x, ref, mass_estimate, Eigen::Vector3d::Zero(), out);
}

void DisturbanceAdaptiveControlLaw::ComputeWithDisturbance(const StateVector& x,
                                                           const ReferenceSample& ref,
                                                           double mass_estimate,
                                                           const Eigen::Vector3d& d_hat,
                                                           PositionControlOutput* out) const {
  nominal_.Compute(x, ref, mass_estimate, out);
  // F_d is linear in the bracket: a term added there adds g_q⁻¹ times it to F_d.
  const auto kinematics = Kinematics(x);
  const double m_hat = std::max(mass_estimate, 0.0);
  Eigen::Vector3d bracket = -d_hat;
  if (compensation_.swing_reference == SwingReference::kAcceleration) {
    // u_L = −K_pL(γ − γ_d) − K_dL γ̇ is the nominal u_L plus K_pL γ_d, which enters the bracket
    // through L [cβ p2, p3] like the rest of u_L.
    const Eigen::Vector2d du_l =
        out->gains.kpl.cwiseProduct(EquilibriumSwing(ref.acceleration, model_.gravity));
    const double alpha = out->swing(0), beta = out->swing(1);
    const double ca = std::cos(alpha), sa = std::sin(alpha);
    const double cb = std::cos(beta), sb = std::sin(beta);
    const Eigen::Vector3d p2(0.0, ca, -sa);
    const Eigen::Vector3d p3(-cb, -sb * sa, -sb * ca);
    bracket += model_.cable_length * (cb * p2 * du_l(0) + p3 * du_l(1));
    out->u_l += du_l;
  }
  Eigen::Vector3d force = out->force + model_.quadrotor_mass * bracket +
                          m_hat * kinematics.n.dot(bracket) * kinematics.n;
  if (compensation_.drag_compensation) {
    force -= DragDisturbance::Force(compensation_.drag, kinematics.v);
  }
  out->force = force;
  out->thrust = force.norm();
  out->desired_attitude = DesiredAttitude(force, model_.heading);
}

}  // namespace slung
