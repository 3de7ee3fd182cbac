#pragma once

#include <string>

#include "systems/controllers/parameter_adaptive_control_law.h"
#include "systems/controllers/position_controller.h"

namespace slung {

/// The paper's position and swing controller (eq. 50–52, 67–68) as a block: a
/// PositionController running ParameterAdaptiveControlLaw, with the swing command "u_l"
/// (2, rad/s²) after the common outputs "thrust", "desired_attitude", "u_q", "force".
class ParameterAdaptivePositionController final : public PositionController {
 public:
  ParameterAdaptivePositionController(const ControllerModel& model, const GainSchedule& schedule,
                                      std::string name = "position_controller");

  const ParameterAdaptiveControlLaw& law() const;
};

}  // namespace slung
