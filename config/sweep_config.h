#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "systems/math/counter_random.h"  // SplitMix64

namespace slung {

/// One value of a swept parameter: a number, a word (e.g. a gain-schedule file) or a list
/// of numbers (e.g. a vector key such as wind.mean).
struct SweepValue {
  bool is_number = true;
  bool is_list = false;  ///< `text` is the list in YAML flow form, "[1, 0, 0]"
  double number = 0.0;
  std::string text;  ///< when !is_number

  static SweepValue Number(double v);
  static SweepValue Text(std::string s);
  /// "%.10g" of the number (C locale) or the text, as in flights.csv.
  std::string ToString() const;
  /// The value as YAML text to set in the scenario: numbers in the shortest form that reads
  /// back exactly; with `broadcast` > 0 a number becomes a list of that many copies.
  std::string ToYaml(int broadcast = 0) const;
  bool operator==(const SweepValue& other) const = default;
};

/// One swept scenario key and how its values are chosen.
struct SweepParameter {
  /// Dotted scenario key, e.g. "payload.mass" (docs/scenarios.md lists them).
  std::string key;
  enum class Distribution {
    kUniform,     ///< Monte Carlo: U(a = min, b = max)
    kLogUniform,  ///< Monte Carlo: exp(U(ln a, ln b)), 0 < a < b
    kNormal,      ///< Monte Carlo: N(a = mean, b = std²)
    kChoice,      ///< Monte Carlo: one of `values`, equally likely
    kGrid,        ///< grid: every one of `values` (a list or a linspace)
  };
  Distribution distribution = Distribution::kGrid;
  double a = 0.0;
  double b = 0.0;
  std::vector<SweepValue> values;
  /// > 0: each number is written as a list of this many equal numbers (e.g. one turbulence
  /// intensity for the three axes of wind.turbulence.sigma).
  int broadcast = 0;
};

/// A campaign file (SWEEP.yaml; keys in docs/sweeps.md), validated.
struct SweepConfig {
  std::string source;         ///< the sweep file, for messages
  std::string scenario_path;  ///< resolved against the sweep file's directory
  std::string scenario_text;  ///< its contents, read once (what the hash covers)
  std::uint64_t seed = 0;     ///< campaign seed
  enum class Mode { kMonteCarlo, kGrid };
  Mode mode = Mode::kMonteCarlo;
  int flights = 0;  ///< Monte Carlo: as given; grid: product of the value counts × repeats
  int repeats = 1;  ///< grid: flights per grid point (each with its own seed)
  std::vector<SweepParameter> parameters;
  /// Scenario keys set for every flight before the swept ones (dotted key → its value as
  /// YAML text; ScenarioOverlay applies them).
  std::vector<std::pair<std::string, std::string>> overrides;
  std::vector<std::string> metrics;  ///< names from SweepMetricNames(), in output order
  /// A flight whose metric exceeds the limit counts as failed (status "threshold").
  std::vector<std::pair<std::string, double>> failure_limits;
  /// FNV-1a 64 of the sweep file's bytes and the scenario file's bytes, hex: a resumed
  /// campaign must have the same one.
  std::string hash;
};

/// One top-level key of a sweep file, as docs/sweeps.md lists it.
struct SweepKey {
  const char* name;
  const char* default_text;
  const char* meaning;
};
/// Every top-level key of a sweep file, in the order of docs/sweeps.md; the reader accepts
/// exactly these.
const std::vector<SweepKey>& SweepKeys();
/// The key table of docs/sweeps.md (header included).
std::string SweepKeysMarkdown();

/// Every metric a campaign can record per flight, in the default output order.
const std::vector<std::string>& SweepMetricNames();

/// Reads and validates a sweep file. Throws ConfigError naming the file, the key and the
/// expected range (an unknown key comes with the nearest valid one). Does not check the
/// scenario keys themselves: SweepCampaign does that by parsing the scenario.
SweepConfig LoadSweepConfig(const std::string& path);
/// Same from text; `scenario` paths resolve against `base_directory`.
SweepConfig ParseSweepConfig(const std::string& text, const std::string& source,
                             const std::string& base_directory = ".");

/// FNV-1a 64 of `bytes`, continuing from `state`.
std::uint64_t Fnv1a64(const std::string& bytes, std::uint64_t state = 14695981039346656037ull);

/// The uniform variate in (0, 1) of (campaign seed, flight, parameter, draw): a pure function
/// (counter-based), so a flight's samples do not depend on which thread or rank flies it.
double SweepUniform(std::uint64_t seed, int flight, int parameter, int draw);
/// The scenario seed (top-level key `seed`) of flight `flight`: SplitMix64 of (campaign seed,
/// flight).
std::uint64_t SweepFlightSeed(std::uint64_t seed, int flight);

}  // namespace slung
