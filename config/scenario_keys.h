#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "config/config_reader.h"
#include "config/scenario.h"

namespace slung {

/// One key of a scenario file: what docs/scenarios.md lists for it and, for a value of one
/// of the common kinds, how it is read, checked and written to summary.json. Keys with their
/// own reading logic (lists, optional sections, cross-checks) have kind kCustom: the table
/// still holds their name, default and doc, and `read`/`write` when the key is read whole.
struct ScenarioKey {
  enum class Kind { kNumber, kPositive, kBool, kVector, kInt, kChoice, kCustom };
  const char* path;                        ///< dotted key, "vehicle.quadrotor_mass"
  Kind kind;                               ///< how the key is read
  double min = 0.0;                        ///< kNumber, kInt: range
  double max = 0.0;                        ///< kNumber, kInt: range
  const char* default_text = "";           ///< as docs/scenarios.md shows it
  const char* unit = "";                   ///< SI unit, also used in messages
  const char* description = "";            ///< where the default comes from / what the key does
  double& (*number)(Scenario&) = nullptr;  ///< kNumber, kPositive
  bool& (*flag)(Scenario&) = nullptr;      ///< kBool
  double* (*vector)(Scenario&) = nullptr;  ///< kVector: the first of `size` entries
  int size = 0;                            ///< kVector
  long& (*integer)(Scenario&) = nullptr;   ///< kInt
  /// kChoice: the names, in the order of the enum's values.
  const std::vector<std::string>& (*choices)() = nullptr;
  int (*get_choice)(const Scenario&) = nullptr;  ///< kChoice: the enum value as an index
  void (*set_choice)(Scenario&, int) = nullptr;  ///< kChoice
  /// kCustom, optional: reads the key from the reader of its section.
  void (*read)(const ConfigReader&, const std::string& base, Scenario*) = nullptr;
  /// kCustom, optional: writes the key into summary.json's root object.
  void (*write)(const Scenario&, nlohmann::json*) = nullptr;
  /// Optional: a check of the value once its section is read; fails through the section's
  /// reader at `leaf` (the key's last name).
  void (*check)(const ConfigReader& section, const std::string& leaf, const Scenario&) = nullptr;
};

/// Every documented scenario key, in the order of docs/scenarios.md.
const std::vector<ScenarioKey>& ScenarioKeys();

/// Reads the keys of the common kinds (not kCustom) whose section (path without the last name) is
/// `section` from `r` (the reader of that section) into `s`; absent keys keep their value in `s`.
/// Then calls the `read` of the section's custom keys and the `check`s, in table order; `base` is
/// the directory relative file names are resolved against.
void ReadKeys(const ConfigReader& r, const std::string& section, const std::string& base,
              Scenario* s);
/// The direct child names of `section` among the table's keys ("" for the top level).
std::vector<std::string> SectionKeys(const std::string& section);
/// Writes every key of `s` into `j`: the custom keys' `write`, then each key of a common kind
/// at its path.
void WriteKeys(const Scenario& s, nlohmann::json* j);
/// The key table of docs/scenarios.md (header included), one row per key.
std::string ScenarioKeysMarkdown();

}  // namespace slung
