#pragma once

#include <chrono>
#include <functional>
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

/// Receives a streamed flight's log while it flies: consecutive pieces of whole samples, in
/// time order, every trajectory.csv channel (FlightLogChannels).
using LogPieceSink = std::function<void(TimeSeries piece)>;

/// RunScenario with the full log handed to `sink` in pieces of `piece_samples` samples while it
/// flies (the last piece may be shorter), so that trajectory.csv can be written during the
/// flight and the full log is never held: the result's log is empty (a FlightLogSelection of
/// the pieces gives MakeSummary and FlightWarnings what they read). The flight itself (steps,
/// events, values) is RunScenario's with FlightLog::kFull. Small pieces keep the writer's work
/// after the flight (the last piece) short and its memory cache-hot: with 32 samples rather
/// than 256 the 20-s `slung simulate` is faster and longer flights are no slower
/// (`cli_process_bench`, README.md's Performance section).
FlightResult RunScenarioStreamed(const Scenario& scenario, const LogPieceSink& sink,
                                 int piece_samples = 32);

/// summary.json: IAE per channel, final position error, settling time, peak swing, final mass
/// estimate, solver statistics, simulated and wall time, the cable's events (mode changes,
/// slack intervals and time, peak tension, impacts) and the resolved scenario.
nlohmann::json MakeSummary(const Scenario& scenario, const FlightResult& result);

}  // namespace slung
