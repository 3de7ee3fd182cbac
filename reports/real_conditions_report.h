#pragma once

#include <functional>
#include <string>
#include <vector>

#include "analysis/metrics.h"
#include "closed_loop/scenario_runner.h"
#include "config/scenario.h"
#include "reports/report_builder.h"

namespace slung {

/// One flight of a scenario file under real flight conditions (docs/real-conditions.md).
struct RealConditionsFlight {
  std::string file;  ///< the scenario file as given
  Scenario scenario;
  FlightResult result;
  RunMetrics metrics;
  std::string failure;  ///< empty if the flight completed; else why (with the time)
};

/// Flies `scenario` into `result` and computes its `metrics` (payload mass: the final one);
/// returns "" or, if the flight fails (SimulationError), why, with the time.
std::string FlyAndMeasure(const Scenario& scenario, FlightResult* result, RunMetrics* metrics);

/// The example scenarios of real flight conditions shipped in examples/scenarios/, in report
/// order: gusty wind, payload pick-up and release, thrust-limited heavy payload, noisy sensors.
const std::vector<std::string>& RealConditionsExampleNames();

/// Loads every file (ConfigError propagates: bad input) and flies them, `jobs` at a time
/// (0: hardware concurrency; results do not depend on it). A flight that fails numerically or
/// physically (SimulationError) is kept with its `failure` text rather than aborting the rest.
std::vector<RealConditionsFlight> RunRealConditions(
    const std::vector<std::string>& files, int jobs,
    const std::function<void(const std::string&)>& progress = {});

/// The report section "Beyond the paper: real flight conditions": what each scenario switches
/// on, a table of its metrics, and (with `figures`) one PNG per flight written to
/// DIRECTORY/figures/conditions-<name>.png (position error, swing as flown and as seen by the
/// controller, mass estimate against the true mass, thrust against the rotors' limit, wind).
/// Throws FileError if a figure cannot be written; a gnuplot failure is noted in the text.
ReportSection RealConditionsSection(const std::vector<RealConditionsFlight>& flights,
                                    const std::string& directory, bool figures);

/// The section when no scenario is flown, stating `reason`.
ReportSection SkippedRealConditionsSection(const std::string& reason);

/// Title of the sections above.
inline constexpr const char* kRealConditionsTitle = "Beyond the paper: real flight conditions";

}  // namespace slung
