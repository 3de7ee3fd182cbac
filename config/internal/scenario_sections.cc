#include "config/internal/scenario_sections.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <utility>

#include "config/gain_schedule_yaml.h"
#include "config/smc_setup.h"

namespace slung::scenario_sections {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

nlohmann::json Vec(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

// A number, or the word "auto" (kept as NaN: derived from the design, docs/baseline.md §4).
double GetAutoDouble(const ConfigReader& r, const std::string& key, double fallback, double min,
                     double max, const std::string& unit) {
  if (r.ScalarText(key) == "auto") return std::numeric_limits<double>::quiet_NaN();
  return r.GetDouble(key, fallback, min, max, unit);
}

// The schedule in the file at `path`, parsed once per distinct file text: a sweep's thousand
// flights name the same one or two files. Schedules are immutable, so flights on other
// threads share one.
std::shared_ptr<const GainSchedule> LoadGainScheduleOnce(const std::string& path) {
  std::string text = ConfigReader::ReadText(path, "gain schedule file");
  static std::mutex mutex;
  static std::map<std::string, std::pair<std::string, std::shared_ptr<const GainSchedule>>> cache;
  {
    std::lock_guard<std::mutex> lock(mutex);
    const auto it = cache.find(path);
    if (it != cache.end() && it->second.first == text) return it->second.second;
  }
  std::shared_ptr<const GainSchedule> schedule = ParseGainSchedule(text, path);
  std::lock_guard<std::mutex> lock(mutex);
  cache[path] = {std::move(text), schedule};
  return schedule;
}

uint64_t SeedOf(const ConfigReader& root) {
  if (!root.Has("seed")) return 1;
  const std::string text = root.ScalarText("seed");
  const bool digits = !text.empty() && text.size() <= 20 &&
                      text.find_first_not_of("0123456789") == std::string::npos;
  const std::string expected = "expected an integer from 0 to 18446744073709551615";
  if (!digits) root.Fail("seed", expected + ", got '" + text + "'");
  try {
    return std::stoull(text);
  } catch (const std::exception&) {
    root.Fail("seed", expected + ", got '" + text + "'");
  }
}

}  // namespace

void ReadName(const ConfigReader& root, const std::string&, Scenario* s) {
  s->name = root.GetString("name", std::filesystem::path(root.source()).stem().string());
}

void WriteName(const Scenario& s, nlohmann::json* j) { (*j)["name"] = s.name; }

void ReadPayloadChanges(const ConfigReader& payload, const std::string&, Scenario* s) {
  for (const ConfigReader& c : payload.Sequence("changes")) {
    c.ExpectKeys({"time", "mass", "release"});
    if (!c.Has("time")) c.Fail("time", "missing (s)");
    Scenario::PayloadChange change;
    change.time = c.GetPositive("time", 0.0, "s");
    change.release = c.GetBool("release", false);
    if (change.release && c.Has("mass")) {
      c.Fail("mass", "not used with release: true (the hook's mass is payload.hook_mass)");
    }
    if (!change.release && !c.Has("mass")) c.Fail("mass", "missing (kg), or release: true");
    // A release's mass is the hook's, set once payload.hook_mass is read.
    if (!change.release) {
      change.mass = c.GetPositive("mass", 0.0, "kg; a release leaves a light hook, not zero");
    }
    if (!s->payload_changes.empty() && change.time <= s->payload_changes.back().time) {
      c.Fail("time", "expected change times strictly increasing");
    }
    s->payload_changes.push_back(change);
  }
}

void WritePayloadChanges(const Scenario& s, nlohmann::json* j) {
  if (s.payload_changes.empty()) return;
  nlohmann::json changes = nlohmann::json::array();
  for (const auto& c : s.payload_changes) {
    nlohmann::json change = {{"time", c.time}, {"mass", c.mass}};
    if (c.release) change["release"] = true;
    changes.push_back(change);
  }
  (*j)["payload"]["changes"] = changes;
}

void ReadPayloadInitial(const ConfigReader& payload, const std::string&, Scenario* s) {
  const std::string initial = payload.GetString("initial", "hanging");
  if (initial != "hanging" && initial != "on_ground") {
    payload.Fail("initial", "expected `hanging` or `on_ground`, got '" + initial + "'");
  }
  s->payload_on_ground = initial == "on_ground";
  if (payload.Has("ground_height") && !s->payload_on_ground) {
    payload.Fail("ground_height", "used only with initial: on_ground");
  }
  if (s->payload_on_ground) {
    s->vehicle.ground_height = payload.GetDouble("ground_height", 0.0, -1e4, 1e4, "m");
  }
}

void WritePayloadInitial(const Scenario& s, nlohmann::json* j) {
  (*j)["payload"]["initial"] = s.payload_on_ground ? "on_ground" : "hanging";
  if (s.payload_on_ground) (*j)["payload"]["ground_height"] = s.vehicle.ground_height;
}

void ReadQuaternion(const ConfigReader& r, const std::string&, Scenario* s) {
  const Eigen::VectorXd q = r.GetVector("quaternion", s->initial_quaternion);
  // stableNorm: entries near 1e308 would overflow the plain norm to infinity.
  const double norm = q.stableNorm();
  if (!(norm >= 1e-9) || !std::isfinite(norm)) {
    r.Fail("quaternion", "expected a non-zero quaternion [w, x, y, z]");
  }
  s->initial_quaternion = q / norm;
}

void WriteQuaternion(const Scenario& s, nlohmann::json* j) {
  (*j)["initial_state"]["quaternion"] = Vec(s.initial_quaternion);
}

void ReadGainSchedule(const ConfigReader& r, const std::string& base, Scenario* s) {
  const std::string schedule = r.GetString("gain_schedule", "paper");
  if (schedule == "paper") return;
  if (schedule.empty()) r.Fail("gain_schedule", "expected 'paper' or a gain-schedule file, got ''");
  std::filesystem::path path(schedule);
  if (path.is_relative()) path = std::filesystem::path(base) / path;
  s->gain_schedule_file = path.lexically_normal().string();
  try {
    s->gain_schedule = LoadGainScheduleOnce(s->gain_schedule_file);
  } catch (const ConfigError& e) {
    r.Fail("gain_schedule", std::string("cannot load the schedule: ") + e.what());
  }
}

void WriteGainSchedule(const Scenario& s, nlohmann::json* j) {
  nlohmann::json& c = (*j)["controller"];
  c["gain_schedule"] = s.gain_schedule_file.empty() ? "paper" : s.gain_schedule_file;
  c["gain_schedule_description"] = s.gain_schedule ? s.gain_schedule->description() : "";
}

void ReadInitialMassEstimate(const ConfigReader& r, const std::string&, Scenario* s) {
  s->initial_mass_estimate = r.GetDouble("initial_mass_estimate", s->initial_mass_estimate, 0.0,
                                         s->max_mass_estimate, "kg (0 to max_mass_estimate)");
}

void WriteInitialMassEstimate(const Scenario& s, nlohmann::json* j) {
  (*j)["controller"]["initial_mass_estimate"] = s.initial_mass_estimate;
}

void ReadSmc(const ConfigReader& controller, const std::string&, Scenario* s) {
  const ConfigReader r = controller.Child("smc");
  const std::vector<std::string> manual_keys = {"position_bandwidth", "swing_frequency",
                                                "swing_damping",      "horizontal_reaching_rate",
                                                "vertical_bandwidth", "vertical_reaching_rate"};
  std::vector<std::string> keys = {"tuning", "design_mass", "switching_gain", "shaper"};
  keys.insert(keys.end(), manual_keys.begin(), manual_keys.end());
  r.ExpectKeys(keys);
  SmcSpec& smc = s->smc;
  smc.match_var_param = r.GetChoice("tuning", smc.match_var_param ? "match_var_param" : "manual",
                                    {"match_var_param", "manual"}) == "match_var_param";
  SlidingModeDesign& d = smc.design;
  if (smc.match_var_param) {
    for (const std::string& key : manual_keys) {
      if (r.Has(key)) r.Fail(key, "only used with tuning: manual");
    }
    smc.design_mass = r.GetPositive("design_mass", smc.design_mass, "kg");
  } else {
    if (r.Has("design_mass")) r.Fail("design_mass", "only used with tuning: match_var_param");
    d.position_bandwidth = r.GetPositive("position_bandwidth", d.position_bandwidth, "rad/s");
    d.swing_frequency = r.GetPositive("swing_frequency", d.swing_frequency, "rad/s");
    d.swing_damping =
        r.GetDouble("swing_damping", d.swing_damping, 0.0, 0.99, "(0 to 0.99, a damping ratio)");
    d.horizontal_reaching_rate =
        r.GetPositive("horizontal_reaching_rate", d.horizontal_reaching_rate, "1/s");
    d.vertical_bandwidth = r.GetPositive("vertical_bandwidth", d.vertical_bandwidth, "rad/s");
    d.vertical_reaching_rate =
        r.GetPositive("vertical_reaching_rate", d.vertical_reaching_rate, "1/s");
  }
  const Eigen::VectorXd k = r.GetVector("switching_gain", d.switching_gain);
  if ((k.array() <= 0.0).any()) {
    r.Fail("switching_gain", "expected 3 positive switching gains [K_x, K_y, K_z] (m/s^2)");
  }
  d.switching_gain = k;
  const ConfigReader h = r.Child("shaper");
  h.ExpectKeys({"type", "frequency", "damping", "max_sample_period"});
  const std::string type = h.GetChoice("type", "zvd", {"none", "zv", "zvd", "zvdd"});
  s->smc.shaper = type == "none"   ? SmcSpec::Shaper::kNone
                  : type == "zv"   ? SmcSpec::Shaper::kZv
                  : type == "zvdd" ? SmcSpec::Shaper::kZvdd
                                   : SmcSpec::Shaper::kZvd;
  s->smc.shaper_frequency = GetAutoDouble(h, "frequency", s->smc.shaper_frequency, 1e-3, 1e3,
                                          "rad/s (or auto: sqrt(g/L))");
  s->smc.shaper_damping = GetAutoDouble(h, "damping", s->smc.shaper_damping, 0.0, 0.99,
                                        "(0 to 0.99, or auto: swing_damping)");
  s->smc.shaper_max_sample_period =
      h.GetDouble("max_sample_period", s->smc.shaper_max_sample_period, 1e-4, 0.1, "s");
}

void ReadSeed(const ConfigReader& root, const std::string&, Scenario* s) { s->seed = SeedOf(root); }

void WriteSeed(const Scenario& s, nlohmann::json* j) { (*j)["seed"] = s.seed; }

void ReadGusts(const ConfigReader& wind, const std::string&, Scenario* s) {
  for (const ConfigReader& g : wind.Sequence("gusts")) {
    g.ExpectKeys({"start", "duration", "amplitude", "direction"});
    Gust gust;
    gust.start = g.GetDouble("start", gust.start, 0.0, kInf, "s");
    gust.duration = g.GetPositive("duration", gust.duration, "s");
    gust.amplitude = g.GetDouble("amplitude", gust.amplitude, -kInf, kInf, "m/s");
    const Eigen::VectorXd direction = g.GetVector("direction", gust.direction);
    if (direction.norm() < 1e-9) g.Fail("direction", "expected a non-zero direction");
    gust.direction = direction.normalized();
    s->wind.gusts.push_back(gust);
  }
}

void ReadTrajectoryShape(const ConfigReader& r, const std::string&, Scenario* s) {
  TrajectorySpec& t = s->trajectory;
  if (t.type == TrajectorySpec::Type::kSetPoint) {
    r.ExpectKeys({"type", "position"});
    t.set_point = r.GetVector("position", t.set_point);
  } else if (t.type == TrajectorySpec::Type::kHelix) {
    r.ExpectKeys({"type", "radius", "angular_rate", "climb_rate", "center"});
    t.helix.radius = r.GetPositive("radius", t.helix.radius, "m");
    t.helix.angular_rate = r.GetDouble("angular_rate", t.helix.angular_rate, -kInf, kInf, "rad/s");
    t.helix.climb_rate = r.GetDouble("climb_rate", t.helix.climb_rate, -kInf, kInf, "m/s");
    t.helix.center = r.GetVector("center", t.helix.center);
  } else {
    r.ExpectKeys({"type", "waypoints"});
    t.waypoints.clear();
    for (const ConfigReader& w : r.Sequence("waypoints")) {
      w.ExpectKeys({"time", "position"});
      Waypoint p;
      p.time = w.GetDouble("time", 0.0, 0.0, kInf, "s");
      if (!w.Has("position")) w.Fail("position", "missing");
      p.position = w.GetVector("position", Eigen::Vector3d::Zero());
      if (!t.waypoints.empty() && p.time <= t.waypoints.back().time) {
        w.Fail("time", "expected waypoint times strictly increasing");
      }
      t.waypoints.push_back(p);
    }
    if (t.waypoints.size() < 2) r.Fail("waypoints", "expected at least 2 waypoints");
  }
}

void WriteSmc(const Scenario& s, nlohmann::json* j) {
  if (s.controller != ControllerType::kSmc) return;
  const SlidingModeDesign d = ResolveSmcDesign(s);
  const SlidingModeGains g = ResolveSmcGains(s);
  const ResolvedShaper shaper = ResolveSmcShaper(s);
  (*j)["controller"]["smc"] = {
      {"tuning", s.smc.match_var_param ? "match_var_param" : "manual"},
      {"design_mass",
       s.smc.match_var_param ? nlohmann::json(s.smc.design_mass) : nlohmann::json(nullptr)},
      {"position_bandwidth", d.position_bandwidth},
      {"swing_frequency", d.swing_frequency},
      {"swing_damping", d.swing_damping},
      {"horizontal_reaching_rate", d.horizontal_reaching_rate},
      {"vertical_bandwidth", d.vertical_bandwidth},
      {"vertical_reaching_rate", d.vertical_reaching_rate},
      {"switching_gain", Vec(d.switching_gain)},
      {"surface",
       {{"lambda_horizontal", g.lambda_horizontal},
        {"swing_rate_c1", g.swing_rate},
        {"swing_angle_c0", g.swing_angle},
        {"lambda_vertical", g.lambda_vertical},
        {"boundary_layer", Vec(g.boundary_layer)}}},
      {"shaper",
       {{"type", shaper.type},
        {"frequency", shaper.frequency},
        {"damping", shaper.damping},
        {"amplitudes", shaper.impulses.amplitudes},
        {"times", shaper.impulses.times},
        {"sample_period", shaper.sample_period}}}};
}

void WriteThrustToWeight(const Scenario& s, nlohmann::json* j) {
  const double weight = (s.vehicle.quadrotor_mass + s.vehicle.payload_mass) * s.vehicle.gravity;
  (*j)["rotors"]["thrust_to_weight"] = 4.0 * s.rotors.configuration.max_thrust / weight;
}

void WriteGusts(const Scenario& s, nlohmann::json* j) {
  nlohmann::json gusts = nlohmann::json::array();
  for (const Gust& g : s.wind.gusts) {
    gusts.push_back({{"start", g.start},
                     {"duration", g.duration},
                     {"amplitude", g.amplitude},
                     {"direction", Vec(g.direction)}});
  }
  (*j)["wind"]["gusts"] = gusts;
}

void WriteTrajectoryShape(const Scenario& s, nlohmann::json* j) {
  nlohmann::json t;
  switch (s.trajectory.type) {
    case TrajectorySpec::Type::kSetPoint:
      t = {{"position", Vec(s.trajectory.set_point)}};
      break;
    case TrajectorySpec::Type::kHelix:
      t = {{"radius", s.trajectory.helix.radius},
           {"angular_rate", s.trajectory.helix.angular_rate},
           {"climb_rate", s.trajectory.helix.climb_rate},
           {"center", Vec(s.trajectory.helix.center)}};
      break;
    case TrajectorySpec::Type::kMinimumJerk: {
      nlohmann::json w = nlohmann::json::array();
      for (const auto& p : s.trajectory.waypoints) {
        w.push_back({{"time", p.time}, {"position", Vec(p.position)}});
      }
      t = {{"waypoints", w}};
      break;
    }
  }
  (*j)["trajectory"].update(t);
}
}  // namespace slung::scenario_sections
