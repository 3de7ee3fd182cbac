#include "config/design_config.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

#include "common/path_lookup.h"
#include "config/config_reader.h"
#include "config/gain_schedule_yaml.h"

namespace slung {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string Num(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

std::string Resolve(const std::string& file, const std::string& base) {
  std::filesystem::path path(file);
  if (path.is_relative()) path = std::filesystem::path(base) / path;
  return path.lexically_normal().string();
}

// A disturbance-adaptive design flies var_param scenarios (and its own) with its controller,
// the estimator starting at the design's initial gains.
void UseDesignController(const DesignConfig& c, Scenario* s) {
  if (c.controller != ControllerType::kDisturbanceAdaptive) return;
  s->controller = ControllerType::kDisturbanceAdaptive;
  const auto value = [&](DisturbanceGain g) { return c.disturbance[static_cast<int>(g)].initial; };
  s->disturbance_estimator.rate << value(DisturbanceGain::kRateXy), value(DisturbanceGain::kRateXy),
      value(DisturbanceGain::kRateZ);
  s->disturbance_estimator.leakage << value(DisturbanceGain::kLeakageXy),
      value(DisturbanceGain::kLeakageXy), value(DisturbanceGain::kLeakageZ);
}

std::vector<Scenario> LoadScenarios(const ConfigReader& r, const std::string& key,
                                    std::vector<std::string>* files, const std::string& base,
                                    const DesignConfig& c) {
  std::vector<Scenario> scenarios;
  for (std::string& file : *files) {
    file = Resolve(file, base);
    try {
      scenarios.push_back(LoadScenario(file));
    } catch (const ConfigError& e) {
      r.Fail(key, std::string("cannot load scenario: ") + e.what());
    }
    const ControllerType type = scenarios.back().controller;
    if (type != ControllerType::kVarParam && type != c.controller) {
      r.Fail(key, "scenario " + file + " must use controller.type: var_param" +
                      (c.controller == ControllerType::kVarParam
                           ? std::string()
                           : std::string(" or ") + ControllerTypeName(c.controller)));
    }
    UseDesignController(c, &scenarios.back());
  }
  return scenarios;
}

// {min, max, initial} or {fixed: value}; all positive (the optimiser works on log gains).
// A disturbance gain may be fixed at zero (`zero_fixed`): only designed gains need a log.
GainRange ReadRange(const ConfigReader& parent, const std::string& key, const GainRange& fallback,
                    bool zero_fixed = false) {
  if (!parent.Has(key)) return fallback;
  const ConfigReader r = parent.Child(key);
  r.ExpectKeys({"min", "max", "initial", "fixed"});
  GainRange g;
  if (r.Has("fixed")) {
    if (r.Has("min") || r.Has("max") || r.Has("initial")) {
      r.Fail("fixed", "a fixed gain takes no min, max or initial");
    }
    g.fixed = true;
    g.initial =
        zero_fixed ? r.GetDouble("fixed", 0.0, 0.0, kInf, "(>= 0)") : r.GetPositive("fixed", 1.0);
    g.min = g.max = g.initial;
    return g;
  }
  g.min = r.GetPositive("min", fallback.min);
  g.max = r.GetDouble("max", fallback.max, g.min, kInf, "(>= min = " + Num(g.min) + ")");
  if (!(g.max > g.min)) r.Fail("max", "expected max > min = " + Num(g.min));
  const double initial = std::min(std::max(fallback.initial, g.min), g.max);
  g.initial = r.GetDouble("initial", initial, g.min, g.max,
                          "(within [min, max] = [" + Num(g.min) + ", " + Num(g.max) + "])");
  return g;
}

void ReadName(const ConfigReader& root, const std::string&, DesignConfig* c) {
  c->name = root.GetString("name", c->name);
}

void ReadStart(const ConfigReader& root, const std::string& base, DesignConfig* c) {
  const std::string start = root.GetString("start", c->start);
  if (start == "smooth" || start == "initial") {
    c->start = start;
    return;
  }
  c->start = "file";
  if (start.empty()) root.Fail("start", "expected smooth, initial or a schedule file; got ''");
  c->start_file = Resolve(start, base);
  const PathLookup found = LookUpPath(c->start_file);
  if (!std::filesystem::is_regular_file(found.status)) {
    const std::string why = !found.problem.empty()                  ? ": " + found.problem
                            : std::filesystem::exists(found.status) ? " is not a regular file"
                                                                    : " does not exist";
    root.Fail("start", "expected smooth, initial or a schedule file; " + c->start_file + why);
  }
  // Read now, so that a bad schedule is bad input before the design runs, not after.
  try {
    LoadGainSchedule(c->start_file);
  } catch (const std::exception& e) {  // ConfigError, FileError
    root.Fail("start", std::string("the start schedule cannot be used: ") + e.what());
  }
}

void ReadKnots(const ConfigReader& p, const std::string&, DesignConfig* c) {
  c->knots = p.GetNumberList("knots", c->knots, 0.0, 100.0, "kg");
  for (size_t i = 1; i < c->knots.size(); ++i) {
    if (!(c->knots[i] > c->knots[i - 1])) {
      p.Fail("knots", "expected strictly increasing masses; entry " + std::to_string(i) + " (" +
                          Num(c->knots[i]) + ") is not above " + Num(c->knots[i - 1]));
    }
  }
}

void ReadGains(const ConfigReader& g, const std::string&, DesignConfig* c) {
  for (int i = 0; i < kNumKnotGains; ++i) {
    c->gains[i] = ReadRange(g, kKnotGainNames[i], c->gains[i]);
  }
  c->km = ReadRange(g, "km", c->km);
}

void ReadDisturbanceGains(const ConfigReader& d, const std::string&, DesignConfig* c) {
  if (c->controller != ControllerType::kDisturbanceAdaptive) {
    for (const char* name : kDisturbanceGainNames) {
      if (d.Has(name)) {
        d.Fail(name, "used with parametrisation.controller: disturbance_adaptive");
      }
    }
    return;
  }
  for (int i = 0; i < kNumDisturbanceGains; ++i) {
    c->disturbance[i] = ReadRange(d, kDisturbanceGainNames[i], c->disturbance[i], true);
  }
  const GainRange& rate_z = c->disturbance[static_cast<int>(DisturbanceGain::kRateZ)];
  const GainRange& leak_z = c->disturbance[static_cast<int>(DisturbanceGain::kLeakageZ)];
  if ((rate_z.max > 0.0 || rate_z.initial > 0.0) && !(leak_z.min > 0.0)) {
    d.Fail("rate_z",
           "a vertical rate needs a vertical leakage > 0 (leakage_z; a vertical force and a mass "
           "error are not separable in hover, docs/disturbance.md §3)");
  }
}

void ReadObjectiveScenarios(const ConfigReader& o, const std::string& base, DesignConfig* c) {
  c->scenario_files = o.GetStringList("scenarios", "file names");
  if (c->scenario_files.empty()) o.Fail("scenarios", "expected at least one scenario file");
  c->scenarios = LoadScenarios(o, "scenarios", &c->scenario_files, base, *c);
}

void ReadMasses(const ConfigReader& o, const std::string&, DesignConfig* c) {
  c->masses = o.GetNumberList("masses", c->masses, 0.0, 100.0, "kg");
}

void ReadReportScenarios(const ConfigReader& r, const std::string& base, DesignConfig* c) {
  c->report_files = r.GetStringList("scenarios", "file names");
  c->report_scenarios = LoadScenarios(r, "scenarios", &c->report_files, base, *c);
}

void CheckWeights(const ConfigReader& w, const std::string& leaf, const DesignConfig& c) {
  if (c.weights.sum() <= 0.0) w.Fail(leaf, "expected at least one positive weight");
}

void CheckStabilityMax(const ConfigReader& r, const std::string& leaf, const DesignConfig& c) {
  if (c.stability_mass_max < c.stability_mass_min) {
    r.Fail(leaf, "expected max >= min = " + Num(c.stability_mass_min) + " kg");
  }
}

void CheckStabilityStep(const ConfigReader& r, const std::string& leaf, const DesignConfig& c) {
  if ((c.stability_mass_max - c.stability_mass_min) / c.stability_mass_step > 100000) {
    r.Fail(leaf, "too fine: more than 100000 masses");
  }
}

void ReadReferenceSchedule(const ConfigReader& r, const std::string& base, DesignConfig* c) {
  if (!r.Has("schedule")) r.Fail("schedule", "expected a gain-schedule file");
  c->reference_file = Resolve(r.GetString("schedule", ""), base);
  try {
    c->reference_schedule = LoadGainSchedule(c->reference_file);
  } catch (const std::exception& e) {  // ConfigError, FileError
    r.Fail("schedule", std::string("the reference schedule cannot be used: ") + e.what());
  }
}

void CheckCableMax(const ConfigReader& r, const std::string& leaf, const DesignConfig& c) {
  if (c.uncertainty_cable_max < c.uncertainty_cable_min) {
    r.Fail(leaf, "expected max >= min = " + Num(c.uncertainty_cable_min) + " m");
  }
}

double NominalCableLength(const DesignConfig& c) {
  return c.scenarios.empty() ? 1.0 : c.scenarios.front().vehicle.cable_length;
}

double NominalAttitudeFrequency(const DesignConfig& c) {
  return c.scenarios.empty() ? 30.0 : c.scenarios.front().attitude_natural_frequency;
}

const std::vector<std::string>& CompareNames() {
  static const std::vector<std::string> names = {"channel_total", "each_case"};
  return names;
}

const std::vector<std::string>& DesignControllerNames() {
  // The default last, as the other choices (the key test sets the first name).
  static const std::vector<std::string> names = {"disturbance_adaptive", "var_param"};
  return names;
}

const std::vector<std::string>& InterpolationNames() {
  static const std::vector<std::string> names = {"linear", "monotone_cubic"};
  return names;
}

DesignConfig Read(const ConfigReader& root, const std::string& base) {
  const KeyTable<DesignConfig>& keys = DesignKeys();
  DesignConfig c;
  c.source = root.source();
  root.ExpectKeys(SectionKeys(keys, ""));
  ReadKeys(keys, root, "", base, &c);
  const ConfigReader p = root.Child("parametrisation");
  ReadSection(keys, p, "parametrisation", base, &c);
  ReadSection(keys, p.Child("gains"), "parametrisation.gains", base, &c);
  ReadSection(keys, p.Child("disturbance"), "parametrisation.disturbance", base, &c);
  const ConfigReader o = root.Child("objective");
  ReadSection(keys, o, "objective", base, &c);
  ReadSection(keys, o.Child("weights"), "objective.weights", base, &c);
  const ConfigReader k = root.Child("constraints");
  ReadSection(keys, k, "constraints", base, &c);
  ReadSection(keys, k.Child("stability_masses"), "constraints.stability_masses", base, &c);
  for (const char* stage : {"smooth_stage", "global_stage", "local_stage", "report"}) {
    ReadSection(keys, root.Child(stage), stage, base, &c);
  }
  if (c.start == "smooth" && !c.smooth_enabled) {
    root.Fail("start", "start: smooth needs smooth_stage.enabled: true");
  }
  return c;
}

}  // namespace

// The rows of docs/design.md's key table.
const KeyTable<DesignConfig>& DesignKeys() {
  using C = DesignConfig;
  using key::Checked;
  constexpr auto* Number = &key::Number<C>;
  constexpr auto* Positive = &key::Positive<C>;
  constexpr auto* Flag = &key::Flag<C>;
  constexpr auto* Int = &key::Int<C>;
  constexpr auto* Custom = &key::Custom<C>;
  using key::AtMost;
  using key::Derived;
  static const KeyTable<C> keys = {
      Custom("name", "`design`", "", "names the run in the summaries", ReadName, nullptr),
      Custom("parametrisation.knots", "[0, 0.4, 0.8, 1.2]", "kg",
             "payload-mass knots, kg, strictly increasing", ReadKnots, nullptr),
      key::Choice<C>(
          "parametrisation.interpolation", "`monotone_cubic`",
          "`monotone_cubic` (PCHIP) or `linear`", InterpolationNames,
          [](const C& c) { return static_cast<int>(c.interpolation); },
          [](C& c, int i) { c.interpolation = static_cast<KnotGainSchedule::Interpolation>(i); }),
      Custom("parametrisation.gains.kpq_xy", "min 0.2, max 10, initial 1", "1/s²",
             "K_pq,xy at every knot, 1/s²; each gain is `{min, max, initial}` or `{fixed: value}`",
             ReadGains, nullptr),
      Custom("parametrisation.gains.kpq_z", "min 1, max 30, initial 6", "1/s²", "K_pq,z, 1/s²",
             nullptr, nullptr),
      Custom("parametrisation.gains.kdq_xy", "min 0.5, max 15, initial 3", "1/s", "K_dq,xy, 1/s",
             nullptr, nullptr),
      Custom("parametrisation.gains.kdq_z", "min 1, max 20, initial 7", "1/s", "K_dq,z, 1/s",
             nullptr, nullptr),
      Custom("parametrisation.gains.kpl", "min 0.1, max 20, initial 2", "1/s²", "K_pL, 1/s²",
             nullptr, nullptr),
      Custom("parametrisation.gains.kdl", "min 0.1, max 15, initial 1.5", "1/s", "K_dL, 1/s",
             nullptr, nullptr),
      Custom("parametrisation.gains.km", "fixed 1/3", "kg s/m", "k_m, kg s/m, one for all masses",
             nullptr, nullptr),
      key::Choice<C>(
          "parametrisation.controller", "`var_param`",
          "the controller designed, flown and certified: `var_param` (A2) or "
          "`disturbance_adaptive` (the 14-state loop with m̂ and δ̂, "
          "[disturbance.md](disturbance.md) §7; its gains below join the design)",
          DesignControllerNames,
          [](const C& c) { return c.controller == ControllerType::kDisturbanceAdaptive ? 0 : 1; },
          [](C& c, int i) {
            c.controller =
                i == 0 ? ControllerType::kDisturbanceAdaptive : ControllerType::kVarParam;
          }),
      Custom("parametrisation.disturbance.rate_xy", "min 0.05, max 5, initial 1", "1/s",
             "disturbance_adaptive: adaptation rate c_x = c_y of δ̂, 1/s, one for all masses; "
             "`{min, max, initial}` or `{fixed: value}` (≥ 0)",
             ReadDisturbanceGains, nullptr),
      Custom("parametrisation.disturbance.rate_z", "fixed 0", "1/s",
             "vertical rate c_z, 1/s (needs `leakage_z` > 0)", nullptr, nullptr),
      Custom("parametrisation.disturbance.leakage_xy", "fixed 0", "1/s",
             "horizontal leakage σ_x = σ_y, 1/s (> 0 leaves a steady offset)", nullptr, nullptr),
      Custom("parametrisation.disturbance.leakage_z", "fixed 1", "1/s", "vertical leakage σ_z, 1/s",
             nullptr, nullptr),
      Custom("objective.scenarios", "required", "",
             "scenario files flown per evaluation (var_param, or the design's controller; each is "
             "flown with the design's controller)",
             ReadObjectiveScenarios, nullptr),
      Custom("objective.masses", "[0.1, 0.4, 0.7, 1.0, 1.2]", "kg", "true payload masses, kg",
             ReadMasses, nullptr),
      Checked(Number("objective.weights.x", 0.0, kInf, "1", "",
                     "weight of the IAE of x (likewise y, z, alpha, beta)",
                     [](C& c) -> double& { return c.weights[0]; }),
              CheckWeights),
      Number("objective.weights.y", 0.0, kInf, "1", "", "",
             [](C& c) -> double& { return c.weights[1]; }),
      Number("objective.weights.z", 0.0, kInf, "1", "", "",
             [](C& c) -> double& { return c.weights[2]; }),
      Number("objective.weights.alpha", 0.0, kInf, "1", "", "",
             [](C& c) -> double& { return c.weights[3]; }),
      Number("objective.weights.beta", 0.0, kInf, "1", "", "",
             [](C& c) -> double& { return c.weights[4]; }),
      Number("objective.log_period", 1e-4, 1.0, "0.01", "s",
             "s, sampling of the flights for IAE and peak thrust",
             [](C& c) -> double& { return c.log_period; }),
      Number("constraints.margin", 0.0, 100.0, "0.1", "1/s",
             "σ, 1/s: max Re λ(A2(m)) ≤ −σ on the stability grid",
             [](C& c) -> double& { return c.margin; }),
      Number("constraints.stability_masses.min", 0.0, 100.0, "0", "kg", "kg",
             [](C& c) -> double& { return c.stability_mass_min; }),
      Checked(Number("constraints.stability_masses.max", 0.0, 100.0, "1.5", "kg", "kg",
                     [](C& c) -> double& { return c.stability_mass_max; }),
              CheckStabilityMax),
      Checked(Number("constraints.stability_masses.step", 1e-4, 10.0, "0.01", "kg", "kg",
                     [](C& c) -> double& { return c.stability_mass_step; }),
              CheckStabilityStep),
      Positive("constraints.max_thrust", "30", "N",
               "N, total thrust over every simulated flight (with `rotor_limits`, 4 × the rotor "
               "limit is the physical cap)",
               [](C& c) -> double& { return c.max_thrust; }),
      Flag("constraints.rotor_limits", "false",
           "each flight's commanded thrust and torques through its scenario's rotor mixer stay "
           "within `rotors.min_thrust`…`max_thrust` per rotor (a scenario without `rotors:` uses "
           "that section's defaults: X frame, 0.17 m arms, 0–6 N)",
           [](C& c) -> bool& { return c.rotor_limits; }),
      key::Section<C>("constraints.reference", "absent: off",
                      "present: no channel's IAE (x, y, z, α, β) worse than the reference "
                      "schedule's on the objective's cases",
                      [](C& c) -> bool& { return c.reference_enabled; }),
      Custom("constraints.reference.schedule", "required", "",
             "the reference gain-schedule file (e.g. Table 2's)", ReadReferenceSchedule, nullptr),
      key::Choice<C>(
          "constraints.reference.compare", "`each_case`",
          "`each_case`: every (case, channel) pair; `channel_total`: each channel summed over the "
          "cases",
          CompareNames, [](const C& c) { return c.reference_each_case ? 1 : 0; },
          [](C& c, int i) { c.reference_each_case = i == 1; }),
      Number("constraints.reference.tolerance", 0.0, 10.0, "0", "",
             "allowed relative excess: IAE ≤ (1 + tolerance) IAE_ref",
             [](C& c) -> double& { return c.reference_tolerance; }),
      Flag("constraints.continuum", "false",
           "the continuum certificate of A2 (Routh–Hurwitz with margin σ, proven at every mass of "
           "`stability_masses.min`…`max`, docs/stability.md §11); pass/fail",
           [](C& c) -> bool& { return c.continuum; }),
      key::Section<C>("constraints.model_uncertainty", "absent: off",
                      "present: the full loop with attitude dynamics (docs/stability.md §13) "
                      "keeps max Re λ ≤ −σ for every true cable length and bandwidth below",
                      [](C& c) -> bool& { return c.uncertainty_enabled; }),
      Derived(Positive("constraints.model_uncertainty.cable_length.min", "the scenario's L", "m",
                       "m, shortest true cable length (the controller keeps its L)",
                       [](C& c) -> double& { return c.uncertainty_cable_min; }),
              NominalCableLength),
      Checked(Derived(Positive("constraints.model_uncertainty.cable_length.max", "the scenario's L",
                               "m", "m, longest true cable length",
                               [](C& c) -> double& { return c.uncertainty_cable_max; }),
                      NominalCableLength),
              CheckCableMax),
      Derived(AtMost(Positive("constraints.model_uncertainty.attitude_frequency",
                              "the scenario's ω_att", "rad/s",
                              "rad/s, the lowest attitude bandwidth tolerated (checked at 8 "
                              "frequencies from it to 3000 rad/s)",
                              [](C& c) -> double& { return c.uncertainty_attitude_frequency; }),
                     3000.0),
              NominalAttitudeFrequency),
      Number("constraints.model_uncertainty.mass_step", 1e-3, 10.0, "0.1", "kg",
             "kg, payload-mass grid over `stability_masses.min`…`max`",
             [](C& c) -> double& { return c.uncertainty_mass_step; }),
      key::Section<C>("constraints.moving_estimate", "absent: off",
                      "present: a Lyapunov function of A2(m̂(t)) with decay σ over "
                      "`stability_masses.min`…`max` (docs/stability.md §12), found by CSDP",
                      [](C& c) -> bool& { return c.moving_enabled; }),
      Positive("constraints.moving_estimate.max_rate", "∞: a common P", "kg/s",
               "kg/s: P(m) certified for every |dm̂/dt| up to this",
               [](C& c) -> double& { return c.moving_rate; }),
      Custom("start", "`smooth`", "",
             "`smooth` (the H2 stage), `initial` (the initial gains) or a schedule file", ReadStart,
             nullptr),
      Flag("smooth_stage.enabled", "true", "Ipopt on the H2 cost",
           [](C& c) -> bool& { return c.smooth_enabled; }),
      Int("smooth_stage.max_iterations", 1, 100000, "60", "",
          [](C& c) -> long& { return c.smooth_max_iterations; }),
      Number("smooth_stage.mass_step", 1e-3, 10.0, "0.1", "kg", "kg, grid of the H2 cost",
             [](C& c) -> double& { return c.smooth_mass_step; }),
      Flag("global_stage.enabled", "false", "a global search before the local one",
           [](C& c) -> bool& { return c.global_enabled; }),
      Int("global_stage.max_evaluations", 1, 10000000, "200", "",
          [](C& c) -> long& { return c.global_max_evaluations; }),
      Int("global_stage.seed", 0, 2147483647, "1", "", [](C& c) -> long& { return c.seed; }),
      Int("local_stage.max_evaluations", 0, 10000000, "600", "COBYLA evaluations",
          [](C& c) -> long& { return c.local_max_evaluations; }),
      Number("local_stage.initial_step", 1e-6, 10.0, "0.3", "(log-gain units)",
             "COBYLA's initial step in log-gain space",
             [](C& c) -> double& { return c.local_initial_step; }),
      Number("local_stage.xtol_rel", 0.0, 1.0, "1e-4", "", "",
             [](C& c) -> double& { return c.local_xtol_rel; }),
      Custom("report.scenarios", "none", "", "comparison cases for the summary, flown as written",
             ReadReportScenarios, nullptr),
  };
  return keys;
}

std::string DesignKeysMarkdown() {
  std::string md = "| key | default | meaning |\n|---|---|---|\n";
  for (const DesignKey& k : DesignKeys()) {
    md += std::string("| `") + k.path + "` | " + k.default_text + " | " + k.description + " |\n";
  }
  return md;
}

std::vector<double> DesignConfig::StabilityMasses() const {
  std::vector<double> masses;
  const double span = stability_mass_max - stability_mass_min;
  const long n = static_cast<long>(std::floor(span / stability_mass_step + 1e-9));
  for (long i = 0; i <= n; ++i) masses.push_back(stability_mass_min + i * stability_mass_step);
  if (span - n * stability_mass_step > 1e-9 * std::max(1.0, span)) {
    masses.push_back(stability_mass_max);
  }
  return masses;
}

DesignConfig LoadDesignConfig(const std::string& path) {
  const ConfigReader root = ConfigReader::Load(path);
  return Read(root, std::filesystem::path(path).parent_path().string());
}

DesignConfig ParseDesignConfig(const std::string& yaml_text, const std::string& source,
                               const std::string& base_directory) {
  return Read(ConfigReader::Parse(yaml_text, source), base_directory);
}

}  // namespace slung
