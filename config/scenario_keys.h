#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "config/config_reader.h"
#include "config/key_table.h"
#include "config/scenario.h"

namespace slung {

/// One key of a scenario file (config/key_table.h).
using ScenarioKey = ConfigKey<Scenario>;

/// Every documented scenario key, in the order of docs/scenarios.md.
const std::vector<ScenarioKey>& ScenarioKeys();

/// ReadKeys of config/key_table.h on ScenarioKeys().
void ReadKeys(const ConfigReader& r, const std::string& section, const std::string& base,
              Scenario* s);
/// The direct child names of `section` among the table's keys ("" for the top level).
std::vector<std::string> SectionKeys(const std::string& section);
/// WriteKeys of config/key_table.h on ScenarioKeys(): the resolved scenario.
void WriteKeys(const Scenario& s, nlohmann::json* j);
/// The key table of docs/scenarios.md (header included), one row per key.
std::string ScenarioKeysMarkdown();

}  // namespace slung
