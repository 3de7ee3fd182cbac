#include "config/design_config.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

#include "config/config_reader.h"

namespace slung {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The keys DesignKeys() allows in `section` ("" for the top level).
std::vector<std::string> Keys(const std::string& section) {
  std::vector<std::string> paths;
  for (const DesignKey& k : DesignKeys()) paths.emplace_back(k.path);
  return ChildNames(paths, section);
}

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

std::vector<Scenario> LoadScenarios(const ConfigReader& r, const std::string& key,
                                    std::vector<std::string>* files, const std::string& base) {
  std::vector<Scenario> scenarios;
  for (std::string& file : *files) {
    file = Resolve(file, base);
    try {
      scenarios.push_back(LoadScenario(file));
    } catch (const ConfigError& e) {
      r.Fail(key, std::string("cannot load scenario: ") + e.what());
    }
    if (scenarios.back().controller != ControllerType::kVarParam) {
      r.Fail(key, "scenario " + file + " must use controller.type: var_param");
    }
  }
  return scenarios;
}

// {min, max, initial} or {fixed: value}; all positive (the optimiser works on log gains).
GainRange ReadRange(const ConfigReader& parent, const std::string& key, const GainRange& fallback) {
  if (!parent.Has(key)) return fallback;
  const ConfigReader r = parent.Child(key);
  r.ExpectKeys({"min", "max", "initial", "fixed"});
  GainRange g;
  if (r.Has("fixed")) {
    if (r.Has("min") || r.Has("max") || r.Has("initial")) {
      r.Fail("fixed", "a fixed gain takes no min, max or initial");
    }
    g.fixed = true;
    g.initial = r.GetPositive("fixed", 1.0);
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

GainRange Range(double min, double max, double initial) {
  GainRange g;
  g.min = min;
  g.max = max;
  g.initial = initial;
  return g;
}

DesignConfig Read(const ConfigReader& root, const std::string& base) {
  DesignConfig c;
  c.source = root.source();
  root.ExpectKeys(Keys(""));
  c.name = root.GetString("name", c.name);

  // Defaults bracket Table 2 (K_pq = diag(1, 1, 6), K_dq ≈ 3, 7, K_pL ≈ 3.2 m, K_dL ≈ 2 m).
  c.gains[static_cast<int>(KnotGain::kKpqXy)] = Range(0.2, 10.0, 1.0);
  c.gains[static_cast<int>(KnotGain::kKpqZ)] = Range(1.0, 30.0, 6.0);
  c.gains[static_cast<int>(KnotGain::kKdqXy)] = Range(0.5, 15.0, 3.0);
  c.gains[static_cast<int>(KnotGain::kKdqZ)] = Range(1.0, 20.0, 7.0);
  c.gains[static_cast<int>(KnotGain::kKpl)] = Range(0.1, 20.0, 2.0);
  c.gains[static_cast<int>(KnotGain::kKdl)] = Range(0.1, 15.0, 1.5);
  c.km.fixed = true;
  c.km.min = c.km.max = c.km.initial = 1.0 / 3.0;

  const ConfigReader p = root.Child("parametrisation");
  p.ExpectKeys(Keys("parametrisation"));
  c.knots = p.GetNumberList("knots", c.knots, 0.0, 100.0, "kg");
  for (size_t i = 1; i < c.knots.size(); ++i) {
    if (!(c.knots[i] > c.knots[i - 1])) {
      p.Fail("knots", "expected strictly increasing masses; entry " + std::to_string(i) + " (" +
                          Num(c.knots[i]) + ") is not above " + Num(c.knots[i - 1]));
    }
  }
  c.interpolation =
      p.GetChoice("interpolation", "monotone_cubic", {"linear", "monotone_cubic"}) == "linear"
          ? KnotGainSchedule::Interpolation::kPiecewiseLinear
          : KnotGainSchedule::Interpolation::kMonotoneCubic;
  const ConfigReader g = p.Child("gains");
  g.ExpectKeys(Keys("parametrisation.gains"));
  for (int i = 0; i < kNumKnotGains; ++i) c.gains[i] = ReadRange(g, kKnotGainNames[i], c.gains[i]);
  c.km = ReadRange(g, "km", c.km);

  const ConfigReader o = root.Child("objective");
  o.ExpectKeys(Keys("objective"));
  c.scenario_files = o.GetStringList("scenarios", "file names");
  if (c.scenario_files.empty()) o.Fail("scenarios", "expected at least one scenario file");
  c.scenarios = LoadScenarios(o, "scenarios", &c.scenario_files, base);
  c.masses = o.GetNumberList("masses", c.masses, 0.0, 100.0, "kg");
  const ConfigReader w = o.Child("weights");
  w.ExpectKeys(Keys("objective.weights"));
  const char* channels[] = {"x", "y", "z", "alpha", "beta"};
  for (int i = 0; i < 5; ++i) c.weights[i] = w.GetDouble(channels[i], 1.0, 0.0, kInf, "(>= 0)");
  if (c.weights.sum() <= 0.0) w.Fail("x", "expected at least one positive weight");
  c.log_period = o.GetDouble("log_period", c.log_period, 1e-4, 1.0, "s");

  const ConfigReader k = root.Child("constraints");
  k.ExpectKeys(Keys("constraints"));
  c.margin = k.GetDouble("margin", c.margin, 0.0, 100.0, "1/s");
  const ConfigReader sm = k.Child("stability_masses");
  sm.ExpectKeys(Keys("constraints.stability_masses"));
  c.stability_mass_min = sm.GetDouble("min", c.stability_mass_min, 0.0, 100.0, "kg");
  c.stability_mass_max =
      sm.GetDouble("max", c.stability_mass_max, c.stability_mass_min, 100.0, "kg (>= min)");
  c.stability_mass_step = sm.GetDouble("step", c.stability_mass_step, 1e-4, 10.0, "kg");
  if ((c.stability_mass_max - c.stability_mass_min) / c.stability_mass_step > 100000) {
    sm.Fail("step", "too fine: more than 100000 masses");
  }
  c.max_thrust = k.GetPositive("max_thrust", c.max_thrust, "N");

  const std::string start = root.GetString("start", c.start);
  if (start == "smooth" || start == "initial") {
    c.start = start;
  } else {
    c.start = "file";
    c.start_file = Resolve(start, base);
    if (!std::filesystem::exists(c.start_file)) {
      root.Fail("start",
                "expected smooth, initial or a schedule file; " + c.start_file + " does not exist");
    }
  }

  const ConfigReader s1 = root.Child("smooth_stage");
  s1.ExpectKeys(Keys("smooth_stage"));
  c.smooth_enabled = s1.GetBool("enabled", c.smooth_enabled);
  c.smooth_max_iterations = s1.GetInt("max_iterations", c.smooth_max_iterations, 1, 100000);
  c.smooth_mass_step = s1.GetDouble("mass_step", c.smooth_mass_step, 1e-3, 10.0, "kg");
  if (c.start == "smooth" && !c.smooth_enabled) {
    root.Fail("start", "start: smooth needs smooth_stage.enabled: true");
  }

  const ConfigReader s2 = root.Child("global_stage");
  s2.ExpectKeys(Keys("global_stage"));
  c.global_enabled = s2.GetBool("enabled", c.global_enabled);
  c.global_max_evaluations = s2.GetInt("max_evaluations", c.global_max_evaluations, 1, 10000000);
  c.seed = s2.GetInt("seed", c.seed, 0, 2147483647);

  const ConfigReader s3 = root.Child("local_stage");
  s3.ExpectKeys(Keys("local_stage"));
  c.local_max_evaluations = s3.GetInt("max_evaluations", c.local_max_evaluations, 0, 10000000);
  c.local_initial_step =
      s3.GetDouble("initial_step", c.local_initial_step, 1e-6, 10.0, "(log-gain units)");
  c.local_xtol_rel = s3.GetDouble("xtol_rel", c.local_xtol_rel, 0.0, 1.0);

  const ConfigReader rep = root.Child("report");
  rep.ExpectKeys(Keys("report"));
  c.report_files = rep.GetStringList("scenarios", "file names");
  c.report_scenarios = LoadScenarios(rep, "scenarios", &c.report_files, base);
  return c;
}

}  // namespace

const std::vector<DesignKey>& DesignKeys() {
  static const std::vector<DesignKey> keys = {
      {"name", "`design`", "names the run in the summaries"},
      {"parametrisation.knots", "[0, 0.4, 0.8, 1.2]",
       "payload-mass knots, kg, strictly increasing"},
      {"parametrisation.interpolation", "`monotone_cubic`", "`monotone_cubic` (PCHIP) or `linear`"},
      {"parametrisation.gains.kpq_xy", "min 0.2, max 10, initial 1",
       "K_pq,xy at every knot, 1/s²; each gain is `{min, max, initial}` or `{fixed: value}`"},
      {"parametrisation.gains.kpq_z", "min 1, max 30, initial 6", "K_pq,z, 1/s²"},
      {"parametrisation.gains.kdq_xy", "min 0.5, max 15, initial 3", "K_dq,xy, 1/s"},
      {"parametrisation.gains.kdq_z", "min 1, max 20, initial 7", "K_dq,z, 1/s"},
      {"parametrisation.gains.kpl", "min 0.1, max 20, initial 2", "K_pL, 1/s²"},
      {"parametrisation.gains.kdl", "min 0.1, max 15, initial 1.5", "K_dL, 1/s"},
      {"parametrisation.gains.km", "fixed 1/3", "k_m, kg s/m, one for all masses"},
      {"objective.scenarios", "required", "scenario files flown per evaluation (var_param)"},
      {"objective.masses", "[0.1, 0.4, 0.7, 1.0, 1.2]", "true payload masses, kg"},
      {"objective.weights.x", "1", "weight of the IAE of x (likewise y, z, alpha, beta)"},
      {"objective.weights.y", "1", ""},
      {"objective.weights.z", "1", ""},
      {"objective.weights.alpha", "1", ""},
      {"objective.weights.beta", "1", ""},
      {"objective.log_period", "0.01", "s, sampling of the flights for IAE and peak thrust"},
      {"constraints.margin", "0.1", "σ, 1/s: max Re λ(A2(m)) ≤ −σ on the stability grid"},
      {"constraints.stability_masses.min", "0", "kg"},
      {"constraints.stability_masses.max", "1.5", "kg"},
      {"constraints.stability_masses.step", "0.01", "kg"},
      {"constraints.max_thrust", "30", "N, over every simulated flight"},
      {"start", "`smooth`",
       "`smooth` (the H2 stage), `initial` (the initial gains) or a schedule file"},
      {"smooth_stage.enabled", "true", "Ipopt on the H2 cost"},
      {"smooth_stage.max_iterations", "60", ""},
      {"smooth_stage.mass_step", "0.1", "kg, grid of the H2 cost"},
      {"global_stage.enabled", "false", "a global search before the local one"},
      {"global_stage.max_evaluations", "200", ""},
      {"global_stage.seed", "1", ""},
      {"local_stage.max_evaluations", "600", "COBYLA evaluations"},
      {"local_stage.initial_step", "0.3", "COBYLA's initial step in log-gain space"},
      {"local_stage.xtol_rel", "1e-4", ""},
      {"report.scenarios", "none", "comparison cases for the summary, flown as written"},
  };
  return keys;
}

std::string DesignKeysMarkdown() {
  std::string md = "| key | default | meaning |\n|---|---|---|\n";
  for (const DesignKey& k : DesignKeys()) {
    md += std::string("| `") + k.path + "` | " + k.default_text + " | " + k.meaning + " |\n";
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
