#pragma once

#include <chrono>
#include <nlohmann/json.hpp>

#include "closed_loop/closed_loop.h"
#include "config/scenario.h"
#include "systems/framework/time_series.h"
#include "systems/simulation/integrator.h"
#include "systems/simulation/simulator.h"

namespace slung {

/// What one simulated flight produced.
struct FlightResult {
  TimeSeries log;  // trajectory.csv channels, with the time column separate
  IntegratorStatistics statistics;
  std::string integrator;     // description of the integrator used
  double simulated_time = 0;  // s
  double wall_time = 0;       // s (not part of any deterministic output)
  nlohmann::json cable;       // CableEventLog::ToJson (null when not recorded)
};

/// What `simulator` flew on `loop` so far: the log, solver statistics and the wall time since
/// `start`.
FlightResult CollectFlightResult(const ClosedLoop& loop, const Simulator& simulator,
                                 std::chrono::steady_clock::time_point start);

/// Builds the scenario's closed loop and flies it for scenario.duration. Throws
/// SimulationError (with the simulated time) on a numerical or physical failure. With
/// FlightLog::kMetrics the log holds only the channels ComputeRunMetrics reads (same values,
/// same instants, so the same metrics); the solver takes the same steps either way.
FlightResult RunScenario(const Scenario& scenario, FlightLog log = FlightLog::kFull);

/// summary.json: IAE per channel, final position error, settling time, peak swing, final mass
/// estimate, solver statistics, simulated and wall time, the cable's events (mode changes,
/// slack intervals and time, peak tension, impacts) and the resolved scenario.
nlohmann::json MakeSummary(const Scenario& scenario, const FlightResult& result);

}  // namespace slung
