#pragma once

#include <optional>
#include <string>
#include <vector>

namespace slung {

/// The position controller of a scenario (controller.type).
enum class ControllerType {
  kVarParam,             ///< the paper's variable-parameter law with the mass estimator (eq. 53-69)
  kSmc,                  ///< the sliding-mode baseline with its input shaper (docs/baseline.md)
  kDisturbanceAdaptive,  ///< var_param plus an adaptive external-force estimate
                         ///< (docs/disturbance.md)
};

/// The name of `type` in scenario files, summary.json and messages: "var_param", "smc" or
/// "disturbance_adaptive".
const char* ControllerTypeName(ControllerType type);
/// Every name, in enum order.
const std::vector<std::string>& ControllerTypeNames();
/// The type named `name`; nullopt for an unknown name.
std::optional<ControllerType> ParseControllerType(const std::string& name);

}  // namespace slung
