#include "scenario/scenario.h"

#include <filesystem>

#include "scenario/config_reader.h"
#include "systems/controllers/gain_schedule_yaml.h"
#include "systems/controllers/paper_gain_schedule.h"

namespace slung {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void ReadVehicle(const ConfigReader& r, Scenario* s) {
  r.ExpectKeys({"quadrotor_mass", "inertia", "cable_length", "gravity"});
  SlungLoadParameters& p = s->vehicle;
  p.quadrotor_mass = r.GetPositive("quadrotor_mass", p.quadrotor_mass, "kg");
  p.cable_length = r.GetPositive("cable_length", p.cable_length, "m");
  p.gravity = r.GetPositive("gravity", p.gravity, "m/s^2");
  const Eigen::VectorXd inertia = r.GetVector("inertia", p.inertia_diagonal);
  if ((inertia.array() <= 0.0).any()) {
    r.Fail("inertia", "expected 3 positive principal moments (kg m^2)");
  }
  p.inertia_diagonal = inertia;
}

void ReadInitialState(const ConfigReader& r, Scenario* s) {
  r.ExpectKeys({"position", "velocity", "swing", "swing_rate", "quaternion", "body_rates"});
  s->initial_position = r.GetVector("position", s->initial_position);
  s->initial_velocity = r.GetVector("velocity", s->initial_velocity);
  s->initial_swing = r.GetVector("swing", s->initial_swing);
  s->initial_swing_rate = r.GetVector("swing_rate", s->initial_swing_rate);
  s->initial_body_rates = r.GetVector("body_rates", s->initial_body_rates);
  const Eigen::VectorXd q = r.GetVector("quaternion", s->initial_quaternion);
  if (q.norm() < 1e-9) r.Fail("quaternion", "expected a non-zero quaternion [w, x, y, z]");
  s->initial_quaternion = q.normalized();
  if (std::abs(s->initial_swing[1]) >= 1.5) {
    r.Fail("swing", "expected |beta| < 1.5 rad (the payload below the quadrotor, Assumption 2)");
  }
}

void ReadController(const ConfigReader& r, const std::string& base, Scenario* s) {
  r.ExpectKeys({"type", "gain_schedule", "initial_mass_estimate", "max_mass_estimate", "heading",
                "attitude"});
  s->controller = r.GetChoice("type", s->controller, {"var_param"});
  s->max_mass_estimate = r.GetPositive("max_mass_estimate", s->max_mass_estimate, "kg");
  s->initial_mass_estimate =
      r.GetDouble("initial_mass_estimate", s->initial_mass_estimate, 0.0, s->max_mass_estimate,
                  "kg (0 to max_mass_estimate)");
  s->heading = r.GetVector("heading", s->heading);
  if (s->heading.head<2>().norm() < 1e-6) {
    r.Fail("heading", "expected a heading b_1d with a horizontal component");
  }
  const std::string schedule = r.GetString("gain_schedule", "paper");
  if (schedule != "paper") {
    std::filesystem::path path(schedule);
    if (path.is_relative()) path = std::filesystem::path(base) / path;
    s->gain_schedule_file = path.lexically_normal().string();
    try {
      s->gain_schedule = LoadGainSchedule(s->gain_schedule_file);
    } catch (const std::exception& e) {
      r.Fail("gain_schedule", std::string("cannot load the schedule: ") + e.what());
    }
  }
  const ConfigReader a = r.Child("attitude");
  a.ExpectKeys({"natural_frequency", "damping_ratio"});
  s->attitude_natural_frequency =
      a.GetPositive("natural_frequency", s->attitude_natural_frequency, "rad/s");
  s->attitude_damping_ratio = a.GetPositive("damping_ratio", s->attitude_damping_ratio);
}

void ReadDisturbance(const ConfigReader& r, Scenario* s) {
  r.ExpectKeys({"drag"});
  const ConfigReader d = r.Child("drag");
  d.ExpectKeys({"enabled", "mu1", "mu2"});
  s->drag_enabled = d.GetBool("enabled", s->drag_enabled);
  s->drag_mu1 = d.GetDouble("mu1", s->drag_mu1, 0.0, kInf, "N s/m");
  s->drag_mu2 = d.GetDouble("mu2", s->drag_mu2, 0.0, kInf, "N s^2/m^2");
}

void ReadTrajectory(const ConfigReader& r, Scenario* s) {
  TrajectorySpec& t = s->trajectory;
  const std::string type = r.GetChoice("type", "set_point", {"set_point", "helix", "minimum_jerk"});
  if (type == "set_point") {
    r.ExpectKeys({"type", "position"});
    t.type = TrajectorySpec::Type::kSetPoint;
    t.set_point = r.GetVector("position", t.set_point);
  } else if (type == "helix") {
    r.ExpectKeys({"type", "radius", "angular_rate", "climb_rate", "center"});
    t.type = TrajectorySpec::Type::kHelix;
    t.helix.radius = r.GetPositive("radius", t.helix.radius, "m");
    t.helix.angular_rate = r.GetDouble("angular_rate", t.helix.angular_rate, -kInf, kInf, "rad/s");
    t.helix.climb_rate = r.GetDouble("climb_rate", t.helix.climb_rate, -kInf, kInf, "m/s");
    t.helix.center = r.GetVector("center", t.helix.center);
  } else {
    r.ExpectKeys({"type", "waypoints"});
    t.type = TrajectorySpec::Type::kMinimumJerk;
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

void ReadSimulation(const ConfigReader& r, Scenario* s) {
  r.ExpectKeys({"duration", "log_period", "integrator", "relative_tolerance", "absolute_tolerance",
                "max_steps", "max_step_size", "rk4_step_size"});
  s->duration = r.GetPositive("duration", s->duration, "s");
  s->log_period = r.GetPositive("log_period", s->log_period, "s");
  if (s->log_period > s->duration) r.Fail("log_period", "expected log_period <= duration");
  SimulatorConfig& c = s->integrator;
  const std::string method = r.GetChoice("integrator", "cvode_adams",
                                         {"cvode_adams", "cvode_bdf", "rk4"});
  c.integrator = method == "cvode_bdf" ? SimulatorConfig::Integrator::kCvodeBdf
                 : method == "rk4"     ? SimulatorConfig::Integrator::kRungeKutta4
                                       : SimulatorConfig::Integrator::kCvodeAdams;
  c.relative_tolerance = r.GetDouble("relative_tolerance", c.relative_tolerance, 1e-14, 1e-1);
  c.absolute_tolerance = r.GetDouble("absolute_tolerance", c.absolute_tolerance, 1e-16, 1.0);
  c.max_steps = r.GetInt("max_steps", static_cast<int>(c.max_steps), 1, 100000000);
  c.max_step_size = r.GetDouble("max_step_size", c.max_step_size, 0.0, kInf, "s (0: unlimited)");
  c.rk4_step_size = r.GetDouble("rk4_step_size", c.rk4_step_size, 1e-7, 1.0, "s");
}

Scenario Read(const ConfigReader& root, const std::string& base) {
  root.ExpectKeys({"name", "vehicle", "payload", "initial_state", "controller", "disturbance",
                   "trajectory", "simulation"});
  Scenario s;
  s.name = root.GetString("name", std::filesystem::path(root.source()).stem().string());
  ReadVehicle(root.Child("vehicle"), &s);
  const ConfigReader payload = root.Child("payload");
  payload.ExpectKeys({"mass"});
  s.vehicle.payload_mass = payload.GetPositive("mass", s.vehicle.payload_mass, "kg");
  ReadInitialState(root.Child("initial_state"), &s);
  ReadController(root.Child("controller"), base, &s);
  ReadDisturbance(root.Child("disturbance"), &s);
  ReadTrajectory(root.Child("trajectory"), &s);
  ReadSimulation(root.Child("simulation"), &s);
  if (!s.gain_schedule) s.gain_schedule = std::make_shared<PaperGainSchedule>();
  return s;
}

nlohmann::json Vec(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

}  // namespace

Scenario LoadScenario(const std::string& path) {
  const ConfigReader root = ConfigReader::Load(path);
  return Read(root, std::filesystem::path(path).parent_path().string());
}

Scenario ParseScenario(const std::string& yaml_text, const std::string& source,
                       const std::string& base_directory) {
  return Read(ConfigReader::Parse(yaml_text, source), base_directory);
}

nlohmann::json ScenarioToJson(const Scenario& s) {
  using nlohmann::json;
  json j;
  j["name"] = s.name;
  j["vehicle"] = {{"quadrotor_mass", s.vehicle.quadrotor_mass},
                  {"inertia", Vec(s.vehicle.inertia_diagonal)},
                  {"cable_length", s.vehicle.cable_length},
                  {"gravity", s.vehicle.gravity}};
  j["payload"] = {{"mass", s.vehicle.payload_mass}};
  j["initial_state"] = {{"position", Vec(s.initial_position)},
                        {"velocity", Vec(s.initial_velocity)},
                        {"swing", Vec(s.initial_swing)},
                        {"swing_rate", Vec(s.initial_swing_rate)},
                        {"quaternion", Vec(s.initial_quaternion)},
                        {"body_rates", Vec(s.initial_body_rates)}};
  j["controller"] = {
      {"type", s.controller},
      {"gain_schedule", s.gain_schedule_file.empty() ? "paper" : s.gain_schedule_file},
      {"gain_schedule_description", s.gain_schedule ? s.gain_schedule->description() : ""},
      {"initial_mass_estimate", s.initial_mass_estimate},
      {"max_mass_estimate", s.max_mass_estimate},
      {"heading", Vec(s.heading)},
      {"attitude",
       {{"natural_frequency", s.attitude_natural_frequency},
        {"damping_ratio", s.attitude_damping_ratio}}}};
  j["disturbance"] = {
      {"drag", {{"enabled", s.drag_enabled}, {"mu1", s.drag_mu1}, {"mu2", s.drag_mu2}}}};
  json t;
  switch (s.trajectory.type) {
    case TrajectorySpec::Type::kSetPoint:
      t = {{"type", "set_point"}, {"position", Vec(s.trajectory.set_point)}};
      break;
    case TrajectorySpec::Type::kHelix:
      t = {{"type", "helix"},
           {"radius", s.trajectory.helix.radius},
           {"angular_rate", s.trajectory.helix.angular_rate},
           {"climb_rate", s.trajectory.helix.climb_rate},
           {"center", Vec(s.trajectory.helix.center)}};
      break;
    case TrajectorySpec::Type::kMinimumJerk: {
      json w = json::array();
      for (const auto& p : s.trajectory.waypoints) {
        w.push_back({{"time", p.time}, {"position", Vec(p.position)}});
      }
      t = {{"type", "minimum_jerk"}, {"waypoints", w}};
      break;
    }
  }
  j["trajectory"] = t;
  const auto& c = s.integrator;
  const char* method = c.integrator == SimulatorConfig::Integrator::kCvodeBdf ? "cvode_bdf"
                       : c.integrator == SimulatorConfig::Integrator::kRungeKutta4
                           ? "rk4"
                           : "cvode_adams";
  j["simulation"] = {{"duration", s.duration},
                     {"log_period", s.log_period},
                     {"integrator", method},
                     {"relative_tolerance", c.relative_tolerance},
                     {"absolute_tolerance", c.absolute_tolerance},
                     {"max_steps", c.max_steps},
                     {"max_step_size", c.max_step_size},
                     {"rk4_step_size", c.rk4_step_size}};
  return j;
}

}  // namespace slung
