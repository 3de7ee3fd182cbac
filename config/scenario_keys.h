#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "config/config_reader.h"
#include "config/scenario.h"

namespace slung {

/// One key of a scenario file: what docs/scenarios.md lists for it and, for a plain value,
/// how it is read, checked and written to summary.json. Keys with their own reading logic
/// (choices, lists, cross-checks) have kind kCustom: the function named in `description`'s
/// section reads and writes them, the table still holds their name, default and doc.
struct ScenarioKey {
  enum class Kind { kNumber, kPositive, kBool, kVector, kCustom };
  const char* path;              ///< dotted key, "vehicle.quadrotor_mass"
  Kind kind;                     ///< how a plain key is read
  double min;                    ///< kNumber: range
  double max;                    ///< kNumber: range
  const char* default_text;      ///< as docs/scenarios.md shows it
  const char* unit;              ///< SI unit, also used in messages
  const char* description;       ///< where the default comes from / what the key does
  double& (*number)(Scenario&);  ///< kNumber, kPositive
  bool& (*flag)(Scenario&);      ///< kBool
  double* (*vector)(Scenario&);  ///< kVector: the first of `size` entries
  int size;                      ///< kVector
};

/// Every documented scenario key, in the order of docs/scenarios.md.
const std::vector<ScenarioKey>& ScenarioKeys();

/// Reads the plain keys whose section (path without the last name) is `section` from `r`
/// (the reader of that section) into `s`; absent keys keep their value in `s`.
void ReadPlainKeys(const ConfigReader& r, const std::string& section, Scenario* s);
/// The direct child names of `section` among the table's keys ("" for the top level).
std::vector<std::string> SectionKeys(const std::string& section);
/// Writes every plain key of `s` into `j` at its path.
void WritePlainKeys(const Scenario& s, nlohmann::json* j);
/// The key table of docs/scenarios.md (header included), one row per key.
std::string ScenarioKeysMarkdown();

}  // namespace slung
