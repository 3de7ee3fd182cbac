#include "config/sweep_config.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>

#include "common/string_format.h"
#include "config/config_reader.h"
#include "config/internal/yaml_node.h"

namespace slung {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Large enough for any campaign this machine class can fly; small enough that an int indexes it.
constexpr int kMaxFlights = 100000000;

// The shortest "%.{15,16,17}g" that reads back as `v` (0.4, not 0.40000000000000002).
std::string RoundTrip(double v) {
  if (!std::isfinite(v)) return FormatNumber("%g", v);
  for (const char* format : {"%.15g", "%.16g"}) {
    const std::string s = FormatNumber(format, v);
    if (std::strtod(s.c_str(), nullptr) == v) return s;
  }
  return FormatNumber("%.17g", v);
}

// A scalar as a number if it reads as a finite one, else as a word; a list of numbers as a
// list value.
SweepValue ScalarValue(const ConfigReader& r, const std::string& key, const YAML::Node& node) {
  if (node.IsSequence()) {
    std::string text = "[";
    for (const YAML::Node& e : node) {
      double v = 0.0;
      if (!e.IsScalar() || !YAML::convert<double>::decode(e, v) || !std::isfinite(v)) {
        r.Fail(key, "expected lists of finite numbers as list values");
      }
      text += (text.size() > 1 ? ", " : "") + RoundTrip(v);
    }
    SweepValue value = SweepValue::Text(text + "]");
    value.is_list = true;
    return value;
  }
  if (!node.IsScalar()) r.Fail(key, "expected numbers, words or lists of numbers as values");
  double v = 0.0;
  if (YAML::convert<double>::decode(node, v) && std::isfinite(v)) return SweepValue::Number(v);
  return SweepValue::Text(node.Scalar());
}

std::vector<SweepValue> ValueList(const ConfigReader& r, const std::string& key) {
  const YAML::Node node = YamlAt(r, key);
  if (!node.IsSequence() || node.size() == 0) {
    r.Fail(key, "expected a non-empty list of values, e.g. [0.5, 1.0]");
  }
  std::vector<SweepValue> values;
  for (const YAML::Node& element : node) values.push_back(ScalarValue(r, key, element));
  return values;
}

// Reads the one distribution key of a parameter entry.
SweepParameter ReadParameter(const ConfigReader& p, SweepConfig::Mode mode) {
  SweepParameter out;
  const std::vector<std::string> monte_carlo = {"uniform", "log_uniform", "normal", "choice"};
  const std::vector<std::string> grid = {"values", "linspace"};
  const std::vector<std::string>& allowed = mode == SweepConfig::Mode::kGrid ? grid : monte_carlo;
  std::vector<std::string> keys = {"key", "broadcast"};
  keys.insert(keys.end(), allowed.begin(), allowed.end());
  const std::vector<std::string>& other = mode == SweepConfig::Mode::kGrid ? monte_carlo : grid;
  for (const std::string& k : other) {
    if (p.Has(k)) {
      p.Fail(k, std::string("not available in mode ") +
                    (mode == SweepConfig::Mode::kGrid ? "grid (use values or linspace)"
                                                      : "monte_carlo (use uniform, log_uniform, "
                                                        "normal or choice)"));
    }
  }
  p.ExpectKeys(keys);
  if (!p.Has("key")) p.Fail("key", "missing: the dotted scenario key to sweep, e.g. payload.mass");
  out.key = p.GetString("key", "");
  if (out.key.empty() || out.key.front() == '.' || out.key.back() == '.' ||
      out.key.find("..") != std::string::npos) {
    p.Fail("key", "expected a dotted scenario key such as payload.mass, got '" + out.key + "'");
  }
  if (out.key == "seed") {
    p.Fail("key",
           "the scenario seed is set per flight from the campaign seed; sweep it with "
           "the campaign's seed and flights");
  }
  out.broadcast = p.GetInt("broadcast", 0, 1, 1000);
  int given = 0;
  for (const std::string& k : allowed) given += p.Has(k) ? 1 : 0;
  if (given != 1) {
    std::string list;
    for (const std::string& k : allowed) list += (list.empty() ? "" : ", ") + k;
    p.Fail(out.key, "expected exactly one of " + list);
  }
  if (p.Has("uniform") || p.Has("log_uniform")) {
    const bool log = p.Has("log_uniform");
    const ConfigReader d = p.Child(log ? "log_uniform" : "uniform");
    d.ExpectKeys({"min", "max"});
    if (!d.Has("min") || !d.Has("max")) d.Fail(d.Has("min") ? "max" : "min", "missing");
    out.distribution =
        log ? SweepParameter::Distribution::kLogUniform : SweepParameter::Distribution::kUniform;
    out.a = d.GetDouble("min", 0.0, log ? std::numeric_limits<double>::min() : -kInf, kInf,
                        log ? "(> 0 for log_uniform)" : "");
    out.b = d.GetDouble("max", 0.0, out.a, kInf, "(>= min)");
  } else if (p.Has("normal")) {
    const ConfigReader d = p.Child("normal");
    d.ExpectKeys({"mean", "std"});
    if (!d.Has("mean") || !d.Has("std")) d.Fail(d.Has("mean") ? "std" : "mean", "missing");
    out.distribution = SweepParameter::Distribution::kNormal;
    out.a = d.GetDouble("mean", 0.0);
    out.b = d.GetDouble("std", 0.0, 0.0, kInf, "(standard deviation, >= 0)");
  } else if (p.Has("choice")) {
    out.distribution = SweepParameter::Distribution::kChoice;
    out.values = ValueList(p, "choice");
  } else if (p.Has("values")) {
    out.distribution = SweepParameter::Distribution::kGrid;
    out.values = ValueList(p, "values");
  } else {
    const ConfigReader d = p.Child("linspace");
    d.ExpectKeys({"min", "max", "count"});
    for (const char* k : {"min", "max", "count"}) {
      if (!d.Has(k)) d.Fail(k, "missing");
    }
    out.distribution = SweepParameter::Distribution::kGrid;
    const double lo = d.GetDouble("min", 0.0);
    const double hi = d.GetDouble("max", 0.0, lo, kInf, "(>= min)");
    const int count = d.GetInt("count", 2, 1, 100000);
    for (int k = 0; k < count; ++k) {
      // Endpoints exact; interior points from the integer k, never by accumulation.
      const double v = count == 1 ? lo : (k == count - 1 ? hi : lo + (hi - lo) * k / (count - 1));
      out.values.push_back(SweepValue::Number(v));
    }
  }
  return out;
}

std::uint64_t ReadSeed(const ConfigReader& r) {
  if (!r.Has("seed")) return 0;
  const YAML::Node n = YamlAt(r, "seed");
  std::uint64_t seed = 0;
  const std::string text = n.IsScalar() ? n.Scalar() : "";
  if (!n.IsScalar() || text.empty() || text.find_first_not_of("0123456789") != std::string::npos ||
      !YAML::convert<std::uint64_t>::decode(n, seed)) {
    r.Fail("seed", "expected an integer in [0, 18446744073709551615], got '" + text + "'");
  }
  return seed;
}

SweepConfig Read(const ConfigReader& r, const std::string& text, const std::string& base) {
  std::vector<std::string> keys;
  for (const SweepKey& k : SweepKeys()) keys.emplace_back(k.name);
  r.ExpectKeys(keys);
  SweepConfig c;
  c.source = r.source();
  if (!r.Has("scenario")) r.Fail("scenario", "missing: the scenario file every flight starts from");
  std::filesystem::path scenario(r.GetString("scenario", ""));
  if (scenario.empty()) r.Fail("scenario", "expected a scenario file path");
  if (scenario.is_relative()) scenario = std::filesystem::path(base) / scenario;
  c.scenario_path = scenario.lexically_normal().string();
  c.seed = ReadSeed(r);
  c.mode = r.GetChoice("mode", "monte_carlo", {"monte_carlo", "grid"}) == "grid"
               ? SweepConfig::Mode::kGrid
               : SweepConfig::Mode::kMonteCarlo;
  const std::vector<ConfigReader> entries = r.Sequence("parameters");
  for (const ConfigReader& p : entries) {
    c.parameters.push_back(ReadParameter(p, c.mode));
    for (size_t j = 0; j + 1 < c.parameters.size(); ++j) {
      if (c.parameters[j].key == c.parameters.back().key) {
        p.Fail("key", "'" + c.parameters.back().key + "' is swept twice");
      }
    }
  }
  if (c.mode == SweepConfig::Mode::kMonteCarlo) {
    if (r.Has("repeats")) r.Fail("repeats", "only used with mode: grid (use flights)");
    if (!r.Has("flights")) r.Fail("flights", "missing: the number of Monte Carlo flights");
    c.flights = r.GetInt("flights", 1, 1, kMaxFlights);
  } else {
    if (r.Has("flights")) {
      r.Fail("flights", "not used with mode: grid (flights = grid points x repeats)");
    }
    if (c.parameters.empty()) r.Fail("parameters", "a grid needs at least one parameter");
    c.repeats = r.GetInt("repeats", 1, 1, kMaxFlights);
    double points = c.repeats;
    for (const SweepParameter& p : c.parameters) points *= static_cast<double>(p.values.size());
    if (points > kMaxFlights) {
      r.Fail("parameters", "the grid has " + FormatNumber("%.0f", points) +
                               " flights; expected at most " + std::to_string(kMaxFlights));
    }
    c.flights = static_cast<int>(points);
  }
  const ConfigReader overrides = r.Child("overrides");
  for (const std::string& key : overrides.Keys()) {
    if (key.empty() || key == "seed" || key.front() == '.' || key.back() == '.') {
      overrides.Fail(key, "expected a dotted scenario key other than seed");
    }
    for (const SweepParameter& p : c.parameters) {
      if (p.key == key) overrides.Fail(key, "is also a swept parameter");
    }
    c.overrides.emplace_back(key, EmitYaml(YamlAt(overrides, key)));
  }
  const std::vector<std::string>& names = SweepMetricNames();
  if (r.Has("metrics")) {
    const YAML::Node m = YamlAt(r, "metrics");
    if (!m.IsSequence() || m.size() == 0) r.Fail("metrics", "expected a non-empty list of names");
    for (const YAML::Node& n : m) {
      const std::string name = n.IsScalar() ? n.Scalar() : "";
      if (std::find(names.begin(), names.end(), name) == names.end()) {
        const std::string nearest = NearestMatch(name, names);
        r.Fail("metrics", "unknown metric '" + name + "'" +
                              (nearest.empty() ? "" : "; did you mean '" + nearest + "'?") +
                              " (docs/sweeps.md lists them)");
      }
      if (std::find(c.metrics.begin(), c.metrics.end(), name) != c.metrics.end()) {
        r.Fail("metrics", "'" + name + "' is listed twice");
      }
      c.metrics.push_back(name);
    }
  } else {
    c.metrics = names;
  }
  const ConfigReader failure = r.Child("failure");
  failure.ExpectKeys(names);
  for (const std::string& name : names) {
    if (!failure.Has(name)) continue;
    if (std::find(c.metrics.begin(), c.metrics.end(), name) == c.metrics.end()) {
      failure.Fail(name, "the metric must also be listed under metrics");
    }
    c.failure_limits.emplace_back(
        name, failure.GetDouble(name, 0.0, -kInf, kInf, "(largest value of a successful flight)"));
  }
  {
    std::FILE* f = std::fopen(c.scenario_path.c_str(), "rb");
    if (f == nullptr) {
      r.Fail("scenario", "cannot open '" + c.scenario_path + "' (missing or unreadable)");
    }
    char buffer[4096];
    while (size_t n = std::fread(buffer, 1, sizeof(buffer), f)) c.scenario_text.append(buffer, n);
    std::fclose(f);
  }
  std::uint64_t h = Fnv1a64(text);
  h = Fnv1a64(std::string(1, '\0'), h);
  h = Fnv1a64(c.scenario_text, h);
  char hex[17];
  std::snprintf(hex, sizeof(hex), "%016llx", static_cast<unsigned long long>(h));
  c.hash = hex;
  return c;
}

}  // namespace

SweepValue SweepValue::Number(double v) {
  SweepValue s;
  s.is_number = true;
  s.number = v;
  return s;
}

SweepValue SweepValue::Text(std::string t) {
  SweepValue s;
  s.is_number = false;
  s.text = std::move(t);
  return s;
}

std::string SweepValue::ToString() const {
  return is_number ? FormatNumber("%.10g", number) : text;
}

std::string SweepValue::ToYaml(int broadcast) const {
  if (is_list) return text;
  if (!is_number) return EmitYaml(YAML::Node(text));
  const std::string scalar = RoundTrip(number);
  if (broadcast <= 0) return EmitYaml(YAML::Node(scalar));
  YAML::Node list(YAML::NodeType::Sequence);
  for (int k = 0; k < broadcast; ++k) list.push_back(scalar);
  return EmitYaml(list);
}

const std::vector<SweepKey>& SweepKeys() {
  static const std::vector<SweepKey> keys = {
      {"scenario", "required",
       "the scenario file every flight starts from, relative to the sweep file"},
      {"seed", "0", "campaign seed, an integer in [0, 2⁶⁴ − 1]"},
      {"mode", "`monte_carlo`", "`monte_carlo` (random samples) or `grid` (every combination)"},
      {"flights", "required (Monte Carlo)", "number of flights; not allowed with `grid`"},
      {"repeats", "1 (grid)",
       "flights per grid point, each with its own seed (e.g. several turbulence realisations)"},
      {"parameters", "none", "list of swept keys, below"},
      {"overrides", "none",
       "mapping of dotted scenario keys to values set for every flight, e.g. "
       "`{simulation.duration: 10, wind.mean: [2, 0, 0]}`"},
      {"metrics", "all", "which metrics to record, from the list below, in that column order"},
      {"failure", "none",
       "mapping metric → largest value of a successful flight, e.g. "
       "`{steady_state_position_error: 0.05}`"},
  };
  return keys;
}

std::string SweepKeysMarkdown() {
  std::string md = "| key | default | meaning |\n|---|---|---|\n";
  for (const SweepKey& k : SweepKeys()) {
    md += std::string("| `") + k.name + "` | " + k.default_text + " | " + k.meaning + " |\n";
  }
  return md;
}

const std::vector<std::string>& SweepMetricNames() {
  static const std::vector<std::string> names = {"position_iae",
                                                 "iae_x",
                                                 "iae_y",
                                                 "iae_z",
                                                 "iae_alpha",
                                                 "iae_beta",
                                                 "final_position_error",
                                                 "steady_state_position_error",
                                                 "settling_time",
                                                 "overshoot_percent",
                                                 "peak_swing",
                                                 "residual_swing",
                                                 "thrust_effort",
                                                 "final_mass_estimate",
                                                 "relative_mass_error",
                                                 "solver_steps",
                                                 "peak_tension",
                                                 "slack_time",
                                                 "slack_intervals",
                                                 "impact_energy"};
  return names;
}

SweepConfig LoadSweepConfig(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) throw ConfigError(path + ": cannot open the file (missing or unreadable)");
  std::string text;
  char buffer[4096];
  while (size_t n = std::fread(buffer, 1, sizeof(buffer), f)) text.append(buffer, n);
  std::fclose(f);
  return ParseSweepConfig(text, path, std::filesystem::path(path).parent_path().string());
}

SweepConfig ParseSweepConfig(const std::string& text, const std::string& source,
                             const std::string& base_directory) {
  return Read(ConfigReader::Parse(text, source), text,
              base_directory.empty() ? std::string(".") : base_directory);
}

std::uint64_t Fnv1a64(const std::string& bytes, std::uint64_t state) {
  for (unsigned char c : bytes) {
    state ^= c;
    state *= 1099511628211ull;
  }
  return state;
}

double SweepUniform(std::uint64_t seed, int flight, int parameter, int draw) {
  // Nested mixing of each counter: distinct (flight, parameter, draw) give unrelated streams.
  std::uint64_t h = SplitMix64(seed ^ 0x5157454550ull);  // "SWEEP"
  h = SplitMix64(h ^ static_cast<std::uint64_t>(flight));
  h = SplitMix64(h ^
                 (static_cast<std::uint64_t>(parameter) << 32 | static_cast<std::uint32_t>(draw)));
  // 53 random bits, centred in their interval: never 0 or 1.
  return (static_cast<double>(h >> 11) + 0.5) * 0x1.0p-53;
}

std::uint64_t SweepFlightSeed(std::uint64_t seed, int flight) {
  return SplitMix64(SplitMix64(seed ^ 0x464C49474854ull) ^ static_cast<std::uint64_t>(flight));
}

}  // namespace slung
