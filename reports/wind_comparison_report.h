#pragma once

#include <functional>
#include <string>
#include <vector>

#include "analysis/gnuplot.h"
#include "analysis/metrics.h"
#include "closed_loop/scenario_runner.h"
#include "config/scenario.h"
#include "reports/report_builder.h"

namespace slung {

/// One wind case flown by one controller.
struct WindComparisonFlight {
  std::string file;  ///< the scenario file as given
  std::string
      controller;  ///< controller.type set on it ("var_param", "disturbance_adaptive", "smc")
  /// The further settings of a tracking case's extra disturbance_adaptive flights, as
  /// `--set` text ("controller.drag_compensation=true", …); empty for the plain flights.
  std::vector<std::string> sets;
  Scenario scenario;
  FlightResult result;
  RunMetrics metrics;
  std::string failure;  ///< empty if the flight completed; else why (with the time)
};

/// The wind scenarios of examples/scenarios/ the comparison flies, in report order: the steady
/// 3 m/s wind at 0.8 kg, the gusty wind at 1 kg, the paper's helix at 1 kg in a 3 m/s wind.
const std::vector<std::string>& WindComparisonExampleNames();

/// The controllers compared, in column order: var_param, disturbance_adaptive, smc.
const std::vector<std::string>& WindComparisonControllers();

/// The extra disturbance_adaptive flights of a tracking case (a trajectory other than a set
/// point, where the swing reference acts): with the drag feedforward, and with it and the zero
/// swing reference of the printed (68) (docs/disturbance.md §10).
const std::vector<std::vector<std::string>>& WindComparisonTrackingVariants();

/// A flight's label in the table and the figure: the controller, then its further sets.
std::string WindComparisonLabel(const WindComparisonFlight& flight);

/// Loads every file once per controller (as `slung simulate FILE --set controller.type=C`;
/// ConfigError propagates: bad input) and flies them, `jobs` at a time (0: hardware
/// concurrency; results do not depend on it). A flight that fails (SimulationError) is kept
/// with its `failure` text. Flights are ordered file by file, controllers in the order above,
/// then (for a tracking case) the variants above.
std::vector<WindComparisonFlight> RunWindComparison(
    const std::vector<std::string>& files, int jobs,
    const std::function<void(const std::string&)>& progress = {});

/// The figure's panels: per scenario ‖e_p‖ [m] and the swing from the vertical,
/// acos(cos α cos β) [deg], against time, one curve per flight; for a tracking case also both
/// for the disturbance-adaptive flights after the transient (‖e_p‖ in mm); every y axis starts
/// at 0.
std::vector<Figure> WindComparisonPanels(const std::vector<WindComparisonFlight>& flights);

/// The report section "Beyond the paper: the controllers in wind": a table per scenario of
/// final and steady position error, position IAE, peak swing and the final mass estimate for
/// each controller, and (with `figures`) DIRECTORY/figures/wind-comparison.png (‖e_p‖ and the
/// swing from the vertical against time, one row per scenario). Throws FileError if the figure
/// cannot be written; a gnuplot failure is noted in the text.
ReportSection WindComparisonSection(const std::vector<WindComparisonFlight>& flights,
                                    const std::string& directory, bool figures);

/// The section when nothing is flown, stating `reason`.
ReportSection SkippedWindComparisonSection(const std::string& reason);

/// Title of the sections above.
inline constexpr const char* kWindComparisonTitle = "Beyond the paper: the controllers in wind";

}  // namespace slung
