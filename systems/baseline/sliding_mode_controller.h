#pragma once

#include <string>

#include "systems/baseline/sliding_mode_control_law.h"
#include "systems/controllers/position_controller.h"

namespace slung {

/// Sliding-mode position–swing controller, the paper's baseline, as a block: a
/// PositionController running SlidingModeControlLaw, reading the shaped reference, with the
/// sliding surface "surface" (3, s, m/s) after the common outputs "thrust",
/// "desired_attitude", "u_q" (v, drives the MassEstimator as the var-param u_q does),
/// "force".
class SlidingModeController final : public PositionController {
 public:
  /// Throws std::invalid_argument for gains SlidingModeControlLaw rejects.
  SlidingModeController(const ControllerModel& model, const SlidingModeGains& gains,
                        std::string name = "position_controller");

  const SlidingModeControlLaw& law() const;
  const SlidingModeGains& gains() const { return law().gains(); }
  const ControllerModel& model() const { return law().model(); }
};

}  // namespace slung
