#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "config/scenario.h"
#include "config/scenario_overlay.h"
#include "config/sweep_config.h"

namespace slung {

/// What one flight of a campaign produced: a row of flights.csv.
struct SweepFlight {
  int index = 0;
  std::uint64_t seed = 0;  ///< the scenario seed it flew with
  /// "ok"; "threshold" (flew, but a metric exceeded its failure limit); "failed" (numerical or
  /// physical failure: SimulationError etc.); "invalid" (the scenario rejected a sampled value).
  std::string status;
  std::string reason;           ///< why it is not "ok" (empty if ok)
  std::vector<double> metrics;  ///< in SweepConfig::metrics order; NaN when not flown
  bool operator==(const SweepFlight& other) const;
};

/// A validated campaign: turns a flight index into that flight's scenario and flies it.
/// Everything a flight uses is a pure function of (sweep file, scenario file, index), so a
/// flight gives the same row on any thread, rank or rerun (docs/sweeps.md).
class SweepCampaign {
 public:
  /// Checks the scenario with the overrides, then every swept key with its representative
  /// values (grid and choice: each value; uniform: min and max; normal: the mean), each alone
  /// on the scenario: an unknown or misspelt key or an out-of-range value is a ConfigError
  /// now, naming the sweep file and the parameter, not a thousand failed flights later.
  explicit SweepCampaign(SweepConfig config);

  const SweepConfig& config() const { return config_; }
  int flight_count() const { return config_.flights; }

  /// The swept parameters' values of flight `flight` (in SweepConfig::parameters order).
  /// Monte Carlo: drawn with SweepUniform(seed, flight, parameter, draw); grid: flight =
  /// point × repeats + repeat, the first parameter varying slowest.
  std::vector<SweepValue> ParameterValues(int flight) const;
  /// The scenario YAML of flight `flight`: the scenario file, the overrides, the swept values
  /// and `seed: SweepFlightSeed(seed, flight)`.
  std::string ScenarioText(int flight) const;
  /// ScenarioText parsed; throws ConfigError for a value the scenario rejects.
  Scenario FlightScenario(int flight) const;
  /// Flies flight `flight` and computes its metrics. Never throws for a failure of the flight
  /// itself (it becomes the status); std::bad_alloc and the like propagate.
  SweepFlight Fly(int flight) const;

 private:
  ScenarioOverlay::Values FlightValues(int flight) const;
  std::string FlightSource(int flight) const;

  SweepConfig config_;
  ScenarioOverlay overlay_;  // the scenario with the overrides
};

/// Flies `indices` on `jobs` threads (0: one per CPU core), calling `done` (serialised, from
/// any thread) with each finished flight. Returns the flights in the order of `indices`.
/// `stop` (may be null) is polled between flights: when it returns true no new flight starts
/// and the flights not flown are left out of the result.
std::vector<SweepFlight> FlySweepFlights(const SweepCampaign& campaign,
                                         const std::vector<int>& indices, int jobs,
                                         const std::function<void(const SweepFlight&)>& done,
                                         const std::function<bool()>& stop = nullptr);

}  // namespace slung
