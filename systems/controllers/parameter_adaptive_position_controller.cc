#include "systems/controllers/parameter_adaptive_position_controller.h"

#include <memory>

namespace slung {

ParameterAdaptivePositionController::ParameterAdaptivePositionController(
    const ControllerModel& model, const GainSchedule& schedule, std::string name)
    : PositionController(std::make_unique<ParameterAdaptiveControlLaw>(model, schedule),
                         LawSignal::kSwingCommand, std::move(name)) {}

const ParameterAdaptiveControlLaw& ParameterAdaptivePositionController::law() const {
  return static_cast<const ParameterAdaptiveControlLaw&>(PositionController::law());
}

}  // namespace slung
