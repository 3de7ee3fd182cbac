#pragma once

#include <functional>
#include <string>
#include <vector>

#include "analysis/metrics.h"
#include "closed_loop/scenario_runner.h"
#include "config/paper_cases.h"
#include "config/scenario.h"
#include "reports/report_builder.h"
#include "systems/framework/time_series.h"

namespace slung {

/// One flight of the reproduction.
struct ReproductionFlight {
  Scenario scenario;
  FlightResult result;  ///< result.log: the trajectory.csv channels
  TimeSeries tracking;  ///< TrackingFlight::tracking (closed_loop/tracking_flight.h)
  RunMetrics metrics;
  double peak_tilt = 0.0;  ///< max angle between body z and e_3, rad
};

/// Both controllers on one case, and the IAE ratios η = IAE(var-param)/IAE(SMC) (eq. 95).
struct ReproductionCase {
  PaperCase paper;
  ReproductionFlight var_param;
  ReproductionFlight smc;
  IaeRatios eta;
};

struct ReproductionOptions {
  /// Case names (PaperCase::name) to run, in this order; empty: all four.
  std::vector<std::string> cases;
  /// Flights run in parallel; 0: std::thread::hardware_concurrency(). Results do not depend
  /// on it (each flight is independent and deterministic).
  int jobs = 0;
  /// Called (from any thread, serialised) as each flight finishes, with a one-line message.
  std::function<void(const std::string&)> progress;
};

/// Runs every selected case with both controllers. Throws std::invalid_argument naming the
/// valid cases for an unknown case name, SimulationError for a failed flight.
std::vector<ReproductionCase> RunReproduction(const ReproductionOptions& options);

/// The channels of Table 3 as in table3.csv, in the paper's order.
inline constexpr const char* kTable3Channels[5] = {"x", "y", "z", "alpha", "beta"};

/// The metrics of one channel of Table 3: 0…4 are x, y, z, α, β.
const ChannelMetrics& ChannelMetricsOf(const RunMetrics& metrics, int channel);

/// η of one channel of Table 3: 0…4 are x, y, z, α, β.
double ChannelEta(const IaeRatios& ratios, int channel);

/// Whether the measured η of `channel` is on the same side of 1 as the paper's: the same
/// controller has the smaller IAE.
bool SameSideAsPaper(const ReproductionCase& reproduction_case, int channel);

/// How many cells of Table 3 (5 channels × cases) are on the same side of 1 as the paper.
struct Table3Agreement {
  int same = 0;
  int total = 0;
};
Table3Agreement CountTable3Agreement(const std::vector<ReproductionCase>& cases);

/// table3.csv: one row per cell (channel × case) with the measured and the paper's η and
/// whether they are on the same side of 1. Deterministic text (fixed formatting).
std::string FormatTable3Csv(const std::vector<ReproductionCase>& cases);

/// The report's sections on Table 3: "Result" (the agreement count and the cells that do and
/// do not reproduce the paper's pattern) and "Table 3: measured and published η".
void AddTable3Sections(const std::vector<ReproductionCase>& cases, ReportBuilder* report);

}  // namespace slung
