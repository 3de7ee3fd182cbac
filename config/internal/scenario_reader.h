#pragma once

// Reading a scenario from a parsed tree, for config/*.cc (ScenarioOverlay reads a sweep's
// flights from the tree it holds instead of from text).

#include <string>

#include "config/config_reader.h"
#include "config/scenario.h"

namespace slung {

/// The scenario in `root` (a scenario file's top-level mapping); relative paths resolve against
/// `base_directory`. Throws ConfigError like ParseScenario.
Scenario ReadScenario(const ConfigReader& root, const std::string& base_directory);

}  // namespace slung
