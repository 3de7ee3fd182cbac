#include "config/scenario_keys.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "config/internal/scenario_sections.h"

namespace slung {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
using Kind = ScenarioKey::Kind;
namespace sec = scenario_sections;

using Reader = void (*)(const ConfigReader&, const std::string&, Scenario*);
using Writer = void (*)(const Scenario&, nlohmann::json*);

// Without `read`/`write` the key is read and written by the one of its section that has them.
ScenarioKey Custom(const char* path, const char* default_text, const char* unit,
                   const char* description, Reader read = nullptr, Writer write = nullptr) {
  return {.path = path,
          .kind = Kind::kCustom,
          .default_text = default_text,
          .unit = unit,
          .description = description,
          .read = read,
          .write = write};
}

ScenarioKey Number(const char* path, double min, double max, const char* default_text,
                   const char* unit, const char* description, double& (*number)(Scenario&)) {
  return {.path = path,
          .kind = Kind::kNumber,
          .min = min,
          .max = max,
          .default_text = default_text,
          .unit = unit,
          .description = description,
          .number = number};
}

ScenarioKey Positive(const char* path, const char* default_text, const char* unit,
                     const char* description, double& (*number)(Scenario&)) {
  return {.path = path,
          .kind = Kind::kPositive,
          .max = kInf,
          .default_text = default_text,
          .unit = unit,
          .description = description,
          .number = number};
}

ScenarioKey Flag(const char* path, const char* default_text, const char* description,
                 bool& (*flag)(Scenario&)) {
  return {.path = path,
          .kind = Kind::kBool,
          .default_text = default_text,
          .description = description,
          .flag = flag};
}

ScenarioKey Vector(const char* path, int size, const char* default_text, const char* unit,
                   const char* description, double* (*vector)(Scenario&)) {
  return {.path = path,
          .kind = Kind::kVector,
          .default_text = default_text,
          .unit = unit,
          .description = description,
          .vector = vector,
          .size = size};
}

ScenarioKey Int(const char* path, double min, double max, const char* default_text,
                const char* description, long& (*integer)(Scenario&)) {
  return {.path = path,
          .kind = Kind::kInt,
          .min = min,
          .max = max,
          .default_text = default_text,
          .description = description,
          .integer = integer};
}

// `choices` lists the names in the order of the enum that get/set convert to an index.
ScenarioKey Choice(const char* path, const char* default_text, const char* description,
                   const std::vector<std::string>& (*choices)(), int (*get)(const Scenario&),
                   void (*set)(Scenario&, int)) {
  return {.path = path,
          .kind = Kind::kChoice,
          .default_text = default_text,
          .description = description,
          .choices = choices,
          .get_choice = get,
          .set_choice = set};
}

// `key` with a check run after its section is read.
ScenarioKey Checked(ScenarioKey key,
                    void (*check)(const ConfigReader&, const std::string&, const Scenario&)) {
  key.check = check;
  return key;
}

// The checks of single keys, run once their section is read.
void CheckInertia(const ConfigReader& r, const std::string& leaf, const Scenario& s) {
  if ((s.vehicle.inertia_diagonal.array() <= 0.0).any()) {
    r.Fail(leaf, "expected 3 positive principal moments (kg m^2)");
  }
}

void CheckSwing(const ConfigReader& r, const std::string& leaf, const Scenario& s) {
  if (std::abs(s.initial_swing[1]) >= 1.5) {
    r.Fail(leaf,
           "expected |beta| < 1.5 rad (the payload below the quadrotor, "
           "Assumption 2)");
  }
}

void CheckHeading(const ConfigReader& r, const std::string& leaf, const Scenario& s) {
  if (s.heading.head<2>().norm() < 1e-6) {
    r.Fail(leaf, "expected a heading b_1d with a horizontal component");
  }
}

void CheckLogPeriod(const ConfigReader& r, const std::string& leaf, const Scenario& s) {
  if (s.log_period > s.duration) r.Fail(leaf, "expected log_period <= duration");
}

const std::vector<std::string>& TrajectoryTypeNames() {
  static const std::vector<std::string> names = {"set_point", "helix", "minimum_jerk"};
  return names;
}

const std::vector<std::string>& IntegratorNames() {
  static const std::vector<std::string> names = {"cvode_adams", "cvode_bdf", "rk4"};
  return names;
}

// Vehicle, payload, initial state and controller.
std::vector<ScenarioKey> VehicleAndControllerKeys() {
  return {
      Custom("name", "file name without extension", "", "", sec::ReadName, sec::WriteName),
      Positive("vehicle.quadrotor_mass", "1.008", "kg", "paper Sec. IV ($m_q$)",
               [](Scenario& s) -> double& { return s.vehicle.quadrotor_mass; }),
      Checked(Vector("vehicle.inertia", 3, "[11.9e-3, 11.9e-3, 20.8e-3]", "kg m²",
                     "paper Sec. IV ($J$); positive principal moments",
                     [](Scenario& s) { return s.vehicle.inertia_diagonal.data(); }),
              CheckInertia),
      Positive("vehicle.cable_length", "1.0", "m", "paper Sec. IV ($L$)",
               [](Scenario& s) -> double& { return s.vehicle.cable_length; }),
      Positive("vehicle.gravity", "9.81", "m/s²", "",
               [](Scenario& s) -> double& { return s.vehicle.gravity; }),
      Number("vehicle.cable.restitution", 0.0, 1.0, "0", "",
             "restitution $e$ of the snatch when a slack cable tightens: 0 perfectly inelastic "
             "(the cable takes out the radial relative speed), 1 elastic "
             "([docs/model.md](model.md), slack cable)",
             [](Scenario& s) -> double& { return s.vehicle.cable_restitution; }),
      Positive("payload.mass", "0.5", "kg",
               "paper Sec. IV (0.5 and 1 kg are flown); the true mass, unknown to the controller",
               [](Scenario& s) -> double& { return s.vehicle.payload_mass; }),
      Custom("payload.changes", "none", "",
             "pick-up / release in flight: list of `{time, mass}` (s, kg), times increasing and "
             "before `duration`; the payload keeps its position and velocity, and the simulator "
             "restarts the integrator at each change. A release leaves a light hook (mass > 0): "
             "the slung-load model needs a cable with a mass on it. Example: "
             "`examples/scenarios/payload-pickup-release.yaml`",
             sec::ReadPayloadChanges, sec::WritePayloadChanges),
      Vector("initial_state.position", 3, "[0, 0, 0]", "m",
             "Sec. IV-A $p_0$ (the helix files set [1, 0, 0], Sec. IV-B)",
             [](Scenario& s) { return s.initial_position.data(); }),
      Vector("initial_state.velocity", 3, "[0, 0, 0]", "m/s", "at rest",
             [](Scenario& s) { return s.initial_velocity.data(); }),
      Checked(Vector("initial_state.swing", 2, "[0, 0]", "rad",
                     "$(\\alpha, \\beta)$; not given by the paper: payload hanging straight "
                     "down; $|\\beta| < 1.5$ (Assumption 2)",
                     [](Scenario& s) { return s.initial_swing.data(); }),
              CheckSwing),
      Vector("initial_state.swing_rate", 2, "[0, 0]", "rad/s", "at rest",
             [](Scenario& s) { return s.initial_swing_rate.data(); }),
      Custom("initial_state.quaternion", "[1, 0, 0, 0]", "",
             "$R_0 = I$ (Sec. IV); normalised on reading", sec::ReadQuaternion,
             sec::WriteQuaternion),
      Vector("initial_state.body_rates", 3, "[0, 0, 0]", "rad/s", "",
             [](Scenario& s) { return s.initial_body_rates.data(); }),
      Choice(
          "controller.type", "`var_param`",
          "the paper's parameter-adaptive controller (eq. 50–52, 67–69), or `smc`: the "
          "sliding-mode + input-shaping baseline",
          ControllerTypeNames, [](const Scenario& s) { return static_cast<int>(s.controller); },
          [](Scenario& s, int i) { s.controller = static_cast<ControllerType>(i); }),
      Custom("controller.gain_schedule", "`paper`", "",
             "Table 2; or a schedule YAML file (relative to the scenario file)",
             sec::ReadGainSchedule, sec::WriteGainSchedule),
      Custom("controller.initial_mass_estimate", "0", "kg",
             "not given by the paper: the payload is unknown at take-off; at most "
             "`max_mass_estimate`",
             sec::ReadInitialMassEstimate, sec::WriteInitialMassEstimate),
      Positive("controller.max_mass_estimate", "2.0", "kg", "clamp of the estimate, $[0, m_{max}]$",
               [](Scenario& s) -> double& { return s.max_mass_estimate; }),
      Checked(Vector("controller.heading", 3, "[1, 0, 0]", "",
                     "$b_{1d}$ (Sec. IV); needs a horizontal component",
                     [](Scenario& s) { return s.heading.data(); }),
              CheckHeading),
      Positive("controller.attitude.natural_frequency", "30", "rad/s",
               "not given by the paper; attitude loop several times faster than the position "
               "loop ([controllers.md](controllers.md))",
               [](Scenario& s) -> double& { return s.attitude_natural_frequency; }),
      Positive("controller.attitude.damping_ratio", "0.9", "", "same",
               [](Scenario& s) -> double& { return s.attitude_damping_ratio; }),
      Custom("controller.smc", "`tuning: match_var_param`", "",
             "the sliding-mode baseline's keys (used with `type: smc`), listed in "
             "[baseline.md](baseline.md) §6",
             sec::ReadSmc, sec::WriteSmc),
  };
}

// Drag, seed and the real-conditions sections.
std::vector<ScenarioKey> DisturbanceKeys() {
  return {
      Flag("disturbance.drag.enabled", "true", "eq. (94) is on in every paper simulation",
           [](Scenario& s) -> bool& { return s.drag_enabled; }),
      Number("disturbance.drag.mu1", 0.0, kInf, "0.172", "N s/m", "eq. (94)",
             [](Scenario& s) -> double& { return s.drag_mu1; }),
      Number("disturbance.drag.mu2", 0.0, kInf, "0.0025", "N s²/m²",
             "eq. (94), read as quadratic drag in speed ([paper-errata.md](paper-errata.md))",
             [](Scenario& s) -> double& { return s.drag_mu2; }),
      Custom("seed", "1", "",
             "integer 0 … 2⁶⁴−1; seeds every random part of the flight (wind turbulence, sensor "
             "noise): the same seed gives the same bytes; `slung sweep` sets it per flight",
             sec::ReadSeed, sec::WriteSeed),
      Custom("rotors", "absent: ideal actuators", "",
             "present: a `RotorMixer` between the controllers and the plant "
             "([real-conditions.md](real-conditions.md)); `summary.json` adds the "
             "thrust-to-weight ratio $4t_{max}/((m_q+m_p)g)$",
             sec::ReadRotors, sec::WriteRotors),
      Custom("rotors.frame", "`x`", "", "`x` or `plus`"),
      Custom("rotors.arm_length", "0.17", "m",
             "typical 0.35-m-diagonal frame (the paper gives none)"),
      Custom("rotors.yaw_coefficient", "0.016", "m",
             "reaction torque per unit thrust, typical for 10-in. propellers"),
      Custom("rotors.min_thrust", "0", "N per rotor", "$t_{min}$, below `max_thrust`"),
      Custom("rotors.max_thrust", "6", "N per rotor",
             "$t_{max}$; 6 N per rotor gives T/W 1.22 with 1 kg"),
      Custom("rotors.time_constant", "0", "s", "first-order motor lag (0: none; at most 1)"),
      Custom("rotors.freeze_estimator_when_saturated", "true", "",
             "the mass estimate is held while any rotor command is clipped"),
      Custom("wind", "absent: calm air", "",
             "present: a `WindModel`; the drag law acts on the velocity relative to the air",
             sec::ReadWind, sec::WriteWind),
      Custom("wind.mean", "[0, 0, 0]", "m/s", "inertial"),
      Custom("wind.turbulence.sigma", "[0, 0, 0]", "m/s",
             "Dryden intensities $\\sigma_{u,v,w}$ (zero: no turbulence)"),
      Custom("wind.turbulence.scale_length", "[200, 200, 50]", "m", "$L_{u,v,w}$"),
      Custom("wind.turbulence.airspeed", "max(1, \\|mean\\|)", "m/s",
             "$V$ of the frozen-field (Taylor) hypothesis"),
      Custom("wind.turbulence.sample_period", "0.01", "s", "white-noise samples"),
      Custom("wind.gusts", "none", "",
             "list of 1-cosine gusts `{start, duration, amplitude, direction}` (s, s, m/s, "
             "vector), starting before `duration`"),
      Custom("wind.payload_drag.enabled", "false", "",
             "drag on the payload too, relative to the air"),
      Custom("wind.payload_drag.mu1", "0", "N s/m", "linear payload drag"),
      Custom("wind.payload_drag.mu2", "0.009", "N s²/m²",
             "a 0.2-m sphere: $\\tfrac12\\rho C_d A$ with ρ = 1.225 kg/m³, $C_d$ = 0.47"),
      Custom("measurement", "absent: the exact state, continuously", "",
             "present: sampled, noisy measurement and digital control "
             "([measurement.md](measurement.md) lists its keys)",
             sec::ReadMeasurement, sec::WriteMeasurement),
  };
}

// Reference trajectory and integration.
std::vector<ScenarioKey> TrajectoryAndSimulationKeys() {
  return {
      Choice(
          "trajectory.type", "`set_point`", "`set_point`, `helix` or `minimum_jerk`",
          TrajectoryTypeNames,
          [](const Scenario& s) { return static_cast<int>(s.trajectory.type); },
          [](Scenario& s, int i) { s.trajectory.type = static_cast<TrajectorySpec::Type>(i); }),
      Custom("trajectory.position", "[1, 1, 1]", "m", "set point, Sec. IV-A",
             sec::ReadTrajectoryShape, sec::WriteTrajectoryShape),
      Custom("trajectory.radius", "1", "m",
             "helix $p_d = [\\cos 0.3t, \\sin 0.3t, 0.3t]$, Sec. IV-B"),
      Custom("trajectory.angular_rate", "0.3", "rad/s", "helix, Sec. IV-B"),
      Custom("trajectory.climb_rate", "0.3", "m/s", "helix, Sec. IV-B"),
      Custom("trajectory.center", "[0, 0, 0]", "m", "helix, Sec. IV-B"),
      Custom("trajectory.waypoints", "—", "",
             "minimum jerk: list of `{time, position}`, times strictly increasing, at least 2"),
      Positive("simulation.duration", "20", "s",
               "not given by the paper (its figures span about 20 s)",
               [](Scenario& s) -> double& { return s.duration; }),
      Checked(Positive("simulation.log_period", "0.01", "s",
                       "rows of `trajectory.csv`; logging does not change the integration; at "
                       "most `duration`",
                       [](Scenario& s) -> double& { return s.log_period; }),
              CheckLogPeriod),
      Choice(
          "simulation.integrator", "`cvode_adams`", "`cvode_adams`, `cvode_bdf` or `rk4`",
          IntegratorNames,
          [](const Scenario& s) { return static_cast<int>(s.integrator.integrator); },
          [](Scenario& s, int i) {
            s.integrator.integrator = static_cast<SimulatorConfig::Integrator>(i);
          }),
      Number("simulation.relative_tolerance", 1e-14, 1e-1, "1e-6", "", "CVODE",
             [](Scenario& s) -> double& { return s.integrator.relative_tolerance; }),
      Number("simulation.absolute_tolerance", 1e-16, 1.0, "1e-8", "", "CVODE",
             [](Scenario& s) -> double& { return s.integrator.absolute_tolerance; }),
      Int("simulation.max_steps", 1, 100000000, "100000",
          "steps allowed between two outputs before \"too much work\"",
          [](Scenario& s) -> long& { return s.integrator.max_steps; }),
      Number("simulation.max_step_size", 0.0, kInf, "0 (unlimited)", "s", "CVODE",
             [](Scenario& s) -> double& { return s.integrator.max_step_size; }),
      Number("simulation.rk4_step_size", 1e-7, 1.0, "0.001", "s", "RK4 only",
             [](Scenario& s) -> double& { return s.integrator.rk4_step_size; }),
  };
}

std::vector<ScenarioKey> MakeKeys() {
  std::vector<ScenarioKey> keys = VehicleAndControllerKeys();
  for (const auto& part : {DisturbanceKeys(), TrajectoryAndSimulationKeys()}) {
    keys.insert(keys.end(), part.begin(), part.end());
  }
  return keys;
}

std::string SectionOf(const std::string& path) {
  const size_t dot = path.rfind('.');
  return dot == std::string::npos ? "" : path.substr(0, dot);
}

std::string LeafOf(const std::string& path) { return path.substr(path.rfind('.') + 1); }

void ReadPlainKey(const ScenarioKey& k, const ConfigReader& r, Scenario* s) {
  const std::string leaf = LeafOf(k.path);
  switch (k.kind) {
    case Kind::kNumber:
      k.number(*s) = r.GetDouble(leaf, k.number(*s), k.min, k.max, k.unit);
      break;
    case Kind::kPositive:
      k.number(*s) = r.GetPositive(leaf, k.number(*s), k.unit);
      break;
    case Kind::kBool:
      k.flag(*s) = r.GetBool(leaf, k.flag(*s));
      break;
    case Kind::kVector: {
      double* data = k.vector(*s);
      const Eigen::VectorXd v = r.GetVector(leaf, Eigen::Map<Eigen::VectorXd>(data, k.size));
      Eigen::Map<Eigen::VectorXd>(data, k.size) = v;
      break;
    }
    case Kind::kInt:
      k.integer(*s) = r.GetInt(leaf, static_cast<int>(k.integer(*s)), static_cast<int>(k.min),
                               static_cast<int>(k.max));
      break;
    case Kind::kChoice: {
      const std::vector<std::string>& names = k.choices();
      const std::string name = r.GetChoice(leaf, names[k.get_choice(*s)], names);
      k.set_choice(*s,
                   static_cast<int>(std::find(names.begin(), names.end(), name) - names.begin()));
      break;
    }
    case Kind::kCustom:
      break;
  }
}

void WritePlainKey(const ScenarioKey& k, Scenario& s, nlohmann::json* j) {
  std::string pointer = std::string("/") + k.path;
  std::replace(pointer.begin(), pointer.end(), '.', '/');
  nlohmann::json& slot = (*j)[nlohmann::json::json_pointer(pointer)];
  switch (k.kind) {
    case Kind::kNumber:
    case Kind::kPositive:
      slot = k.number(s);
      break;
    case Kind::kBool:
      slot = k.flag(s);
      break;
    case Kind::kVector: {
      const double* data = k.vector(s);
      slot = std::vector<double>(data, data + k.size);
      break;
    }
    case Kind::kInt:
      slot = k.integer(s);
      break;
    case Kind::kChoice:
      slot = k.choices()[k.get_choice(s)];
      break;
    case Kind::kCustom:
      break;
  }
}

}  // namespace

const std::vector<ScenarioKey>& ScenarioKeys() {
  static const std::vector<ScenarioKey> keys = MakeKeys();
  return keys;
}

std::vector<std::string> SectionKeys(const std::string& section) {
  std::vector<std::string> paths;
  for (const ScenarioKey& k : ScenarioKeys()) paths.emplace_back(k.path);
  return ChildNames(paths, section);
}

void ReadKeys(const ConfigReader& r, const std::string& section, const std::string& base,
              Scenario* s) {
  // The common kinds first: a custom key's checks may use them (initial_mass_estimate).
  for (const ScenarioKey& k : ScenarioKeys()) {
    if (k.kind != Kind::kCustom && SectionOf(k.path) == section) ReadPlainKey(k, r, s);
  }
  for (const ScenarioKey& k : ScenarioKeys()) {
    if (k.read != nullptr && SectionOf(k.path) == section) k.read(r, base, s);
  }
  for (const ScenarioKey& k : ScenarioKeys()) {
    if (k.check != nullptr && SectionOf(k.path) == section) k.check(r, LeafOf(k.path), *s);
  }
}

void WriteKeys(const Scenario& scenario, nlohmann::json* j) {
  for (const ScenarioKey& k : ScenarioKeys()) {
    if (k.write != nullptr) k.write(scenario, j);
  }
  // The accessors take a mutable scenario; writing reads only, from a copy.
  Scenario s = scenario;
  for (const ScenarioKey& k : ScenarioKeys()) {
    if (k.kind != Kind::kCustom) WritePlainKey(k, s, j);
  }
}

std::string ScenarioKeysMarkdown() {
  std::ostringstream md;
  md << "| key | default | unit | source of the default |\n|---|---|---|---|\n";
  for (const ScenarioKey& k : ScenarioKeys()) {
    md << "| `" << k.path << "` | " << k.default_text << " | " << k.unit << " | " << k.description
       << " |\n";
  }
  return md.str();
}

}  // namespace slung
