#include "systems/controllers/disturbance_adaptive_control_law.h"

#include <algorithm>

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
  // F_d is linear in the bracket: subtracting δ̂ there is subtracting g_q⁻¹ δ̂ from F_d.
  const auto kinematics = Kinematics(x);
  const double m_hat = std::max(mass_estimate, 0.0);
  Eigen::Vector3d force =
      out->force - model_.quadrotor_mass * d_hat - m_hat * kinematics.n.dot(d_hat) * kinematics.n;
  if (compensation_.drag_compensation) {
    force -= DragDisturbance::Force(compensation_.drag, kinematics.v);
  }
  out->force = force;
  out->thrust = force.norm();
  out->desired_attitude = DesiredAttitude(force, model_.heading);
}

}  // namespace slung
