#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "config/config_reader.h"
#include "config/scenario.h"

namespace slung {

/// A scenario's YAML text with dotted keys ("wind.turbulence.sigma") set over it: a sweep's
/// overrides once, then each flight's swept values and seed (docs/sweeps.md).
class ScenarioOverlay {
 public:
  /// Dotted key → the value as YAML text (SweepValue::ToYaml, SweepConfig::overrides).
  using Values = std::vector<std::pair<std::string, std::string>>;

  /// Applies `overrides` to `scenario_text` (read from `scenario_path`). Throws ConfigError for
  /// malformed YAML, or naming `overrides_source` for a key that runs through a value of the
  /// scenario or names a whole section.
  ScenarioOverlay(const std::string& scenario_text, const std::string& scenario_path,
                  const Values& overrides, const std::string& overrides_source);

  /// The scenario with the overrides, then `values` (errors name `values_source`), and
  /// `seed: seed`, as YAML text.
  std::string Text(const Values& values, std::uint64_t seed,
                   const std::string& values_source) const;
  /// Text() read with ParseScenario as `scenario_source`; relative paths resolve against the
  /// scenario file's directory. Throws ConfigError for a value the scenario rejects.
  Scenario Parse(const Values& values, std::uint64_t seed, const std::string& values_source,
                 const std::string& scenario_source) const;
  /// The scenario with the overrides alone (its own seed kept), read like Parse().
  Scenario ParseBase(const std::string& scenario_source) const;

 private:
  std::string base_text_;  // the scenario with the overrides, as YAML
  std::string base_directory_;
  std::shared_ptr<const ConfigReader::Node> base_tree_;  // base_text_ parsed, once
};

/// Splits each `--set` argument "key=value" into a dotted key and the value as YAML text
/// ("payload.mass=1.2", "wind.turbulence.sigma=[1, 1, 0.5]"). Throws ConfigError naming the
/// argument when it has no '=' or no key.
ScenarioOverlay::Values ParseSetArguments(const std::vector<std::string>& sets);

/// The scenario file at `path` with `sets` (`--set` arguments) applied over it, then read with
/// the checks and messages of a scenario file; a message about a value names the file and the
/// `--set` arguments. Without `sets`, the same as LoadScenario(path).
Scenario LoadScenarioWithSets(const std::string& path, const std::vector<std::string>& sets);

}  // namespace slung
