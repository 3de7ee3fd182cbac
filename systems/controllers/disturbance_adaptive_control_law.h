#pragma once

#include <memory>

#include "systems/controllers/parameter_adaptive_control_law.h"
#include "systems/controllers/position_control_law.h"
#include "systems/controllers/swing_reference.h"
#include "systems/disturbances/drag_disturbance.h"

namespace slung {

/// Options of DisturbanceAdaptiveControlLaw.
struct DisturbanceCompensation {
  /// Feed the modelled drag on the vehicle forward: F_d −= F_drag(ṗ_q) with the drag law of
  /// DragDisturbance in still air (the wind is not known to the controller).
  bool drag_compensation = false;
  DragParameters drag;  // μ1, μ2 of the model
  /// The desired swing γ_d of the swing loop, u_L = −K_pL(γ − γ_d) − K_dL γ̇ (eq. 68 with a
  /// reference): zero as printed, or EquilibriumSwing(p̈_d) so that a turn's lean is not fought
  /// (the scenario default, docs/disturbance.md §10). Off here like the drag feedforward, so
  /// that the default options give the var-param law exactly.
  SwingReference swing_reference = SwingReference::kZero;
};

/// The parameter-adaptive law (eq. 50–52, 67–68) with the estimated external disturbance
/// cancelled in the position loop (docs/disturbance.md):
///
///   F_d = (m_q I + m̂ p1 p1ᵀ)(−ω_q + u_q − δ̂ + L [cβ p2, p3] u_L) − F̂_drag,
///   u_L = −K_pL (γ − γ_d) − K_dL γ̇,
///
/// where δ̂ ≈ g_q F_e (m/s²) comes from DisturbanceEstimator, F̂_drag = −μ1 ṗ_q − μ2 |ṗ_q| ṗ_q
/// is present only with drag compensation and γ_d is the equilibrium swing under p̈_d
/// (EquilibriumSwing) or zero. With δ̂ = 0, no drag compensation and γ_d = 0 this is
/// ParameterAdaptiveControlLaw exactly. R_d and f follow from F_d by eq. (52) and (43).
class DisturbanceAdaptiveControlLaw final : public PositionControlLaw {
 public:
  DisturbanceAdaptiveControlLaw(const ControllerModel& model, const GainSchedule& schedule,
                                const DisturbanceCompensation& compensation = {});
  DisturbanceAdaptiveControlLaw(const DisturbanceAdaptiveControlLaw& other) = default;
  DisturbanceAdaptiveControlLaw& operator=(const DisturbanceAdaptiveControlLaw&) = delete;

  /// With δ̂ = 0.
  void Compute(const StateVector& state, const ReferenceSample& reference, double mass_estimate,
               PositionControlOutput* out) const override;
  void ComputeWithDisturbance(const StateVector& state, const ReferenceSample& reference,
                              double mass_estimate, const Eigen::Vector3d& disturbance_estimate,
                              PositionControlOutput* out) const override;
  bool uses_disturbance_estimate() const override { return true; }
  std::unique_ptr<PositionControlLaw> Clone() const override;

  const ParameterAdaptiveControlLaw& nominal() const { return nominal_; }
  const DisturbanceCompensation& compensation() const { return compensation_; }

 private:
  ParameterAdaptiveControlLaw nominal_;
  DisturbanceCompensation compensation_;
};

}  // namespace slung
