#pragma once

#include <string>

#include "systems/controllers/disturbance_adaptive_control_law.h"
#include "systems/controllers/position_controller.h"

namespace slung {

/// DisturbanceAdaptiveControlLaw as a block: a PositionController with the extra input
/// "disturbance_estimate" (3, δ̂, m/s², from DisturbanceEstimator) and the swing command "u_l"
/// (2, rad/s²) after the common outputs "thrust", "desired_attitude", "u_q", "force".
class DisturbanceAdaptivePositionController final : public PositionController {
 public:
  DisturbanceAdaptivePositionController(const ControllerModel& model, const GainSchedule& schedule,
                                        const DisturbanceCompensation& compensation = {},
                                        std::string name = "position_controller");

  const DisturbanceAdaptiveControlLaw& law() const;
};

}  // namespace slung
