#pragma once

#include <memory>

#include "systems/controllers/parameter_adaptive_control_law.h"
#include "systems/controllers/position_control_law.h"
#include "systems/disturbances/drag_disturbance.h"

namespace slung {

/// Options of DisturbanceAdaptiveControlLaw.
struct DisturbanceCompensation {
  /// Feed the modelled drag on the vehicle forward: F_d −= F_drag(ṗ_q) with the drag law of
  /// DragDisturbance in still air (the wind is not known to the controller).
  bool drag_compensation = false;
  DragParameters drag;  // μ1, μ2 of the model
};

/// The parameter-adaptive law (eq. 50–52, 67–68) with the estimated external disturbance
/// cancelled in the position loop (docs/disturbance.md):
///
///   F_d = (m_q I + m̂ p1 p1ᵀ)(−ω_q + u_q − δ̂ + L [cβ p2, p3] u_L) − F̂_drag,
///
/// where δ̂ ≈ g_q F_e (m/s²) comes from DisturbanceEstimator and F̂_drag = −μ1 ṗ_q − μ2 |ṗ_q| ṗ_q
/// is present only with drag compensation. With δ̂ = 0 and no drag compensation this is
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
