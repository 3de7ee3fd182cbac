#include "closed_loop/scenario_runner.h"

#include <chrono>
#include <stdexcept>

#include "analysis/metrics.h"
#include "closed_loop/cable_event_log.h"
#include "closed_loop/closed_loop.h"
#include "systems/simulation/simulator.h"

namespace slung {

FlightResult CollectFlightResult(const ClosedLoop& loop, const Simulator& simulator,
                                 std::chrono::steady_clock::time_point start) {
  FlightResult result;
  result.log = loop.logger->TakeLog(simulator.get_context());  // the flight is over: no copy
  result.statistics = simulator.statistics();
  result.integrator = simulator.integrator().description();
  result.simulated_time = simulator.get_context().get_time();
  result.wall_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

namespace {

// Flies `loop` through the scenario's payload changes to its end; `monitor` sees the root
// context after every step and event (CableEventLog's records come first).
FlightResult Fly(const Scenario& scenario, ClosedLoop& loop,
                 const std::function<void(const Simulator&)>& reserve,
                 const std::function<void(const Context&)>& monitor,
                 std::chrono::steady_clock::time_point start) {
  Simulator simulator(*loop.diagram, nullptr, scenario.integrator);
  reserve(simulator);
  CableEventLog cable(*loop.diagram, *loop.plant);
  simulator.set_monitor([&cable, &monitor](const Context& root) {
    cable.Record(root);
    if (monitor) monitor(root);
  });
  nlohmann::json releases = nlohmann::json::array();
  for (const Scenario::PayloadChange& change : scenario.payload_changes) {
    simulator.AdvanceTo(change.time);
    Context& plant_context =
        loop.diagram->GetMutableSubsystemContext(*loop.plant, &simulator.get_mutable_context());
    if (change.release) {
      // The payload flies on by itself from here (not simulated): where it left the hook.
      const Eigen::VectorXd payload = loop.plant->payload_output().Eval(plant_context);
      releases.push_back({{"time", change.time},
                          {"payload_mass", loop.plant->payload_mass(plant_context)},
                          {"position", {payload[0], payload[1], payload[2]}},
                          {"velocity", {payload[3], payload[4], payload[5]}}});
    }
    // The simulator notices the changed parameter and restarts the integrator from it.
    loop.plant->SetPayloadMass(&plant_context, change.mass);
  }
  simulator.AdvanceTo(scenario.duration);
  FlightResult result = CollectFlightResult(loop, simulator, start);
  result.cable = cable.ToJson(simulator.get_context(), result.simulated_time);
  result.cable["releases"] = releases;
  return result;
}

}  // namespace

FlightResult RunScenario(const Scenario& scenario, FlightLog log) {
  if (log == FlightLog::kNone) throw std::invalid_argument("RunScenario: a flight needs a log");
  const auto start = std::chrono::steady_clock::now();
  ClosedLoop loop = BuildClosedLoop(scenario, log);
  const auto reserve = [&](const Simulator& simulator) {
    loop.logger->ReserveLog(simulator.get_context(), scenario.duration);
  };
  return Fly(scenario, loop, reserve, nullptr, start);
}

FlightResult RunScenarioStreamed(const Scenario& scenario, const LogPieceSink& sink,
                                 int piece_samples) {
  if (piece_samples < 1) throw std::invalid_argument("RunScenarioStreamed: empty pieces");
  const auto start = std::chrono::steady_clock::now();
  ClosedLoop loop = BuildClosedLoop(scenario, FlightLog::kFull);
  const VectorLogSink& logger = *loop.logger;
  const double piece_time = piece_samples * logger.period();
  // Hands the samples recorded so far on, leaving the logger an empty log with room for a piece.
  const auto hand_on = [&](const Context& root) {
    TimeSeries piece = logger.TakeLog(root);
    logger.ReserveLog(root, piece_time);
    if (!piece.empty()) sink(std::move(piece));
  };
  const Context* log_context = nullptr;  // the logger's, found once: not on every step
  const auto reserve = [&](const Simulator& simulator) {
    log_context = &loop.diagram->GetSubsystemContext(logger, simulator.get_context());
    logger.ReserveLog(simulator.get_context(), piece_time);
  };
  const auto monitor = [&](const Context& root) {
    if (logger.GetLog(*log_context).size() >= piece_samples) hand_on(root);
  };
  FlightResult result = Fly(scenario, loop, reserve, monitor, start);
  // CollectFlightResult took what the last piece had left.
  if (!result.log.empty()) sink(std::move(result.log));
  result.log = TimeSeries();
  return result;
}

nlohmann::json MakeSummary(const Scenario& scenario, const FlightResult& result) {
  MetricsOptions options;
  options.payload_mass = scenario.final_payload_mass();
  const RunMetrics m = ComputeRunMetrics(result.log, options);
  nlohmann::json j;
  j["scenario_name"] = scenario.name;
  j["iae"] = {
      {"x", m.x.iae}, {"y", m.y.iae}, {"z", m.z.iae}, {"alpha", m.alpha.iae}, {"beta", m.beta.iae}};
  j["final_position_error"] = {
      {"x", m.x.final_error},
      {"y", m.y.final_error},
      {"z", m.z.final_error},
      {"norm", std::sqrt(m.x.final_error * m.x.final_error + m.y.final_error * m.y.final_error +
                         m.z.final_error * m.z.final_error)}};
  j["steady_state_position_error"] = m.steady_state_position_error;
  j["settling_time"] = m.settled ? nlohmann::json(m.settling_time) : nlohmann::json(nullptr);
  j["settling_band"] = m.settling_band;
  j["peak_swing"] = m.peak_swing;
  j["residual_swing"] = m.residual_swing;
  j["final_mass_estimate"] = m.final_mass_estimate;
  j["relative_mass_error"] = m.relative_mass_error;
  j["metrics"] = m;
  j["solver"] = {{"integrator", result.integrator},
                 {"steps", result.statistics.steps},
                 {"rhs_evaluations", result.statistics.rhs_evaluations},
                 {"error_test_failures", result.statistics.error_test_failures}};
  if (!result.cable.is_null()) j["cable"] = result.cable;
  j["simulated_time"] = result.simulated_time;
  j["wall_time"] = result.wall_time;
  j["scenario"] = ScenarioToJson(scenario);
  return j;
}

}  // namespace slung
