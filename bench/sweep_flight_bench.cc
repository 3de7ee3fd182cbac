// The per-flight cost of a campaign: flights of examples/sweeps/p2p-monte-carlo.yaml (1,000
// Monte Carlo flights of 20 s) as `slung sweep` flies them (SweepCampaign::Fly: the flight's
// scenario read from the sweep, the flight with the metrics-only log, the cable monitor and
// the metrics), against the same flights with the full trajectory.csv log and against the
// integration alone (no log, no monitor, scenarios read beforehand). Iteration k flies flight
// k mod 1,000, so each benchmark averages over the same mix of masses, cables and schedules.
#include <benchmark/benchmark.h>

#include <vector>

#include "analysis/metrics.h"
#include "campaigns/sweep_campaign.h"
#include "closed_loop/closed_loop.h"
#include "closed_loop/scenario_runner.h"
#include "config/sweep_config.h"
#include "slung_source_paths.h"
#include "systems/simulation/simulator.h"

namespace slung {
namespace {

const SweepCampaign& Campaign() {
  static const SweepCampaign campaign(
      LoadSweepConfig(std::string(SLUNG_SOURCE_DIR) + "/examples/sweeps/p2p-monte-carlo.yaml"));
  return campaign;
}

void Rate(benchmark::State& state) {
  state.counters["flights_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// What `slung sweep --jobs 1` does per flight.
void BM_SweepFlight(benchmark::State& state) {
  const SweepCampaign& campaign = Campaign();
  int k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(campaign.Fly(k).metrics.data());
    k = (k + 1) % campaign.flight_count();
  }
  Rate(state);
}

// The same flight and metrics from the full 100-Hz trajectory.csv log.
void BM_SweepFlightFullLog(benchmark::State& state) {
  const SweepCampaign& campaign = Campaign();
  int k = 0;
  for (auto _ : state) {
    const Scenario scenario = campaign.FlightScenario(k);
    const FlightResult result = RunScenario(scenario, FlightLog::kFull);
    MetricsOptions options;
    options.payload_mass = scenario.final_payload_mass();
    benchmark::DoNotOptimize(ComputeRunMetrics(result.log, options).position_iae);
    k = (k + 1) % campaign.flight_count();
  }
  Rate(state);
}

// The integration alone: the same diagrams without logger or monitor, scenarios read before.
void BM_SweepFlightIntegrationOnly(benchmark::State& state) {
  const SweepCampaign& campaign = Campaign();
  std::vector<Scenario> scenarios;
  for (int i = 0; i < campaign.flight_count(); ++i) scenarios.push_back(campaign.FlightScenario(i));
  int k = 0;
  for (auto _ : state) {
    const Scenario& s = scenarios[k];
    const ClosedLoop loop = BuildClosedLoop(s, FlightLog::kNone);
    Simulator simulator(*loop.diagram, nullptr, s.integrator);
    simulator.AdvanceTo(s.duration);
    benchmark::DoNotOptimize(simulator.get_context().get_time());
    k = (k + 1) % campaign.flight_count();
  }
  Rate(state);
}

BENCHMARK(BM_SweepFlight)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_SweepFlightFullLog)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_SweepFlightIntegrationOnly)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace
}  // namespace slung
