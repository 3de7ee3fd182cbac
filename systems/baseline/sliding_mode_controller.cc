#include "systems/baseline/sliding_mode_controller.h"

#include <memory>

namespace slung {

SlidingModeController::SlidingModeController(const ControllerModel& model,
                                             const SlidingModeGains& gains, std::string name)
    : PositionController(std::make_unique<SlidingModeControlLaw>(model, gains), LawSignal::kSurface,
                         std::move(name)) {}

const SlidingModeControlLaw& SlidingModeController::law() const {
  return static_cast<const SlidingModeControlLaw&>(PositionController::law());
}

}  // namespace slung
