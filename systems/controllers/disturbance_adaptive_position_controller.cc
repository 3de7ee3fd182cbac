#include "systems/controllers/disturbance_adaptive_position_controller.h"

#include <memory>

namespace slung {

DisturbanceAdaptivePositionController::DisturbanceAdaptivePositionController(
    const ControllerModel& model, const GainSchedule& schedule,
    const DisturbanceCompensation& compensation, std::string name)
    : PositionController(
          std::make_unique<DisturbanceAdaptiveControlLaw>(model, schedule, compensation),
          LawSignal::kSwingCommand, std::move(name)) {}

const DisturbanceAdaptiveControlLaw& DisturbanceAdaptivePositionController::law() const {
  return static_cast<const DisturbanceAdaptiveControlLaw&>(PositionController::law());
}

}  // namespace slung
