#include "config/scenario_keys.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "common/string_format.h"
#include "config/internal/scenario_sections.h"

namespace slung {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
namespace sec = scenario_sections;

using key::AtMost;
using key::Checked;
using key::Derived;
using key::UsedIf;
// The row builders, for scenario keys (a lambda converts to the accessor's function pointer).
constexpr auto* Number = &key::Number<Scenario>;
constexpr auto* Positive = &key::Positive<Scenario>;
constexpr auto* Flag = &key::Flag<Scenario>;
constexpr auto* Vector = &key::Vector<Scenario>;
constexpr auto* Int = &key::Int<Scenario>;
constexpr auto* Choice = &key::Choice<Scenario>;
constexpr auto* Section = &key::Section<Scenario>;

ScenarioKey Custom(const char* path, const char* default_text, const char* unit,
                   const char* description,
                   void (*read)(const ConfigReader&, const std::string&, Scenario*) = nullptr,
                   void (*write)(const Scenario&, nlohmann::json*) = nullptr) {
  return key::Custom<Scenario>(path, default_text, unit, description, read, write);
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

// The log is held in memory and written whole: its size is bounded before anything is flown.
void CheckLogPeriod(const ConfigReader& r, const std::string& leaf, const Scenario& s) {
  if (s.log_period > s.duration) r.Fail(leaf, "expected log_period <= duration");
  const double rows = std::floor(s.duration / s.log_period + 1e-9) + 1.0;
  if (rows > static_cast<double>(s.max_log_rows)) {
    r.Fail(leaf, StrFormat("expected at most simulation.max_log_rows = %ld rows of "
                           "trajectory.csv, got duration / log_period + 1 = %.0f; raise "
                           "max_log_rows to allow it",
                           s.max_log_rows, rows));
  }
}

void CheckMinThrust(const ConfigReader& r, const std::string& leaf, const Scenario& s) {
  const RotorConfiguration& c = s.rotors.configuration;
  if (c.min_thrust >= c.max_thrust) {
    r.Fail(leaf, StrFormat("expected min_thrust < max_thrust (%g N)", c.max_thrust));
  }
}

void CheckTurbulenceSigma(const ConfigReader& r, const std::string& leaf, const Scenario& s) {
  if ((s.wind.dryden.sigma.array() < 0.0).any()) {
    r.Fail(leaf, "expected 3 intensities [sigma_u, sigma_v, sigma_w] >= 0 (m/s)");
  }
}

void CheckScaleLength(const ConfigReader& r, const std::string& leaf, const Scenario& s) {
  if ((s.wind.dryden.scale_length.array() <= 0.0).any()) {
    r.Fail(leaf, "expected 3 positive scale lengths [L_u, L_v, L_w] (m)");
  }
}

void CheckKalmanSwingNoise(const ConfigReader& r, const std::string& leaf, const Scenario& s) {
  if (s.measurement.swing_kalman_filter && s.measurement.sensor.swing_angle_std <= 0.0) {
    r.Fail(leaf, "the kalman swing estimator needs a positive angle noise std dev (rad)");
  }
}

void CheckDisturbanceRate(const ConfigReader& r, const std::string& leaf, const Scenario& s) {
  const Eigen::Vector3d& c = s.disturbance_estimator.rate;
  if (!((c.array() >= 0.0).all() && (c.array() <= 100.0).all())) {
    r.Fail(leaf, "expected 3 adaptation rates [c_x, c_y, c_z], each in [0, 100] (1/s)");
  }
}

void CheckDisturbanceLeakage(const ConfigReader& r, const std::string& leaf, const Scenario& s) {
  const DisturbanceEstimatorParameters& p = s.disturbance_estimator;
  if (!((p.leakage.array() >= 0.0).all() && (p.leakage.array() <= 100.0).all())) {
    r.Fail(leaf, "expected 3 leakage rates [sigma_x, sigma_y, sigma_z], each in [0, 100] (1/s)");
  }
  if (p.rate.z() > 0.0 && !(p.leakage.z() > 0.0)) {
    r.Fail(leaf,
           "expected a positive vertical leakage sigma_z with a vertical rate c_z > 0 (a "
           "vertical force and a mass error are not separable in hover)");
  }
}

bool UsesDisturbanceEstimate(const Scenario& s) {
  return s.controller == ControllerType::kDisturbanceAdaptive;
}

bool KalmanSwingEstimator(const Scenario& s) { return s.measurement.swing_kalman_filter; }
bool MeasuredSwingRates(const Scenario& s) { return !s.measurement.swing_kalman_filter; }

const std::vector<std::string>& FrameNames() {
  static const std::vector<std::string> names = {"x", "plus"};
  return names;
}

// In the order of SwingReference.
const std::vector<std::string>& SwingReferenceNames() {
  static const std::vector<std::string> names = {"zero", "acceleration"};
  return names;
}

const std::vector<std::string>& SwingEstimatorNames() {
  static const std::vector<std::string> names = {"none", "kalman"};
  return names;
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
      AtMost(Positive("vehicle.quadrotor_mass", "1.008", "kg", "paper Sec. IV ($m_q$)",
                      [](Scenario& s) -> double& { return s.vehicle.quadrotor_mass; }),
             100.0),
      Checked(Vector("vehicle.inertia", 3, "[11.9e-3, 11.9e-3, 20.8e-3]", "kg m²",
                     "paper Sec. IV ($J$); positive principal moments",
                     [](Scenario& s) { return s.vehicle.inertia_diagonal.data(); }),
              CheckInertia),
      AtMost(Positive("vehicle.cable_length", "1.0", "m", "paper Sec. IV ($L$)",
                      [](Scenario& s) -> double& { return s.vehicle.cable_length; }),
             50.0),
      AtMost(Positive("vehicle.gravity", "9.81", "m/s²", "",
                      [](Scenario& s) -> double& { return s.vehicle.gravity; }),
             30.0),
      Number("vehicle.cable.restitution", 0.0, 1.0, "0", "",
             "restitution $e$ of the snatch when a slack cable tightens: 0 perfectly inelastic "
             "(the cable takes out the radial relative speed), 1 elastic "
             "([docs/model.md](model.md), slack cable)",
             [](Scenario& s) -> double& { return s.vehicle.cable_restitution; }),
      AtMost(Positive(
                 "payload.mass", "0.5", "kg",
                 "paper Sec. IV (0.5 and 1 kg are flown); the true mass, unknown to the controller",
                 [](Scenario& s) -> double& { return s.vehicle.payload_mass; }),
             100.0),
      Custom("payload.changes", "none", "",
             "pick-up / release in flight: list of `{time, mass}` (s, kg), times increasing and "
             "before `duration`; the payload keeps its position and velocity, and the simulator "
             "restarts the integrator at each change. `{time, release: true}` releases the "
             "payload: it detaches and the hook (`hook_mass`) stays on the cable. Examples: "
             "`examples/scenarios/payload-pickup-release.yaml`, `release-mid-flight.yaml`",
             sec::ReadPayloadChanges, sec::WritePayloadChanges),
      AtMost(Positive("payload.hook_mass", "0.05", "kg",
                      "what stays on the cable after a release (the model needs a mass at the "
                      "cable's end)",
                      [](Scenario& s) -> double& { return s.hook_mass; }),
             100.0),
      Custom("payload.initial", "`hanging`", "",
             "`hanging` (from a taut cable, `initial_state.swing`) or `on_ground`: resting on "
             "the ground straight below the vehicle, which must be above the ground by less "
             "than the cable's length; the payload lifts off when the cable's pull exceeds its "
             "weight ([docs/model.md](model.md) §8). Example: "
             "`examples/scenarios/pickup-from-ground.yaml`",
             sec::ReadPayloadInitial, sec::WritePayloadInitial),
      Custom("payload.ground_height", "0", "m", "height of the ground (with `initial: on_ground`)"),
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
          "the paper's parameter-adaptive controller (eq. 50–52, 67–69), `smc`: the "
          "sliding-mode + input-shaping baseline, or `disturbance_adaptive`: var_param with an "
          "adaptive estimate of the external force ([disturbance.md](disturbance.md))",
          ControllerTypeNames, [](const Scenario& s) { return static_cast<int>(s.controller); },
          [](Scenario& s, int i) { s.controller = static_cast<ControllerType>(i); }),
      Custom("controller.gain_schedule", "`paper`", "",
             "Table 2; or a schedule YAML file (relative to the scenario file)",
             sec::ReadGainSchedule, sec::WriteGainSchedule),
      Custom("controller.initial_mass_estimate", "0", "kg",
             "not given by the paper: the payload is unknown at take-off; at most "
             "`max_mass_estimate`",
             sec::ReadInitialMassEstimate, sec::WriteInitialMassEstimate),
      Flag("controller.hold_estimate_when_slack", "true",
           "the mass estimate is held while the cable is slack (a load cell's \"cable taut\" "
           "flag, [real-conditions.md](real-conditions.md))",
           [](Scenario& s) -> bool& { return s.hold_estimate_when_slack; }),
      AtMost(Positive("controller.max_mass_estimate", "2.0", "kg",
                      "clamp of the estimate, $[0, m_{max}]$",
                      [](Scenario& s) -> double& { return s.max_mass_estimate; }),
             100.0),
      Checked(Vector("controller.heading", 3, "[1, 0, 0]", "",
                     "$b_{1d}$ (Sec. IV); needs a horizontal component",
                     [](Scenario& s) { return s.heading.data(); }),
              CheckHeading),
      AtMost(
          Positive("controller.attitude.natural_frequency", "30", "rad/s",
                   "not given by the paper; attitude loop several times faster than the position "
                   "loop ([controllers.md](controllers.md))",
                   [](Scenario& s) -> double& { return s.attitude_natural_frequency; }),
          1000.0),
      AtMost(Positive("controller.attitude.damping_ratio", "0.9", "", "same",
                      [](Scenario& s) -> double& { return s.attitude_damping_ratio; }),
             10.0),
      UsedIf(Checked(Vector("controller.disturbance.rate", 3, "[1, 1, 0]", "1/s",
                            "adaptation rates $c$ of the disturbance estimate "
                            "$\\dot{\\hat\\delta} = -c \\odot u_q - \\sigma \\odot \\hat\\delta$, "
                            "each 0 to 100",
                            [](Scenario& s) { return s.disturbance_estimator.rate.data(); }),
                     CheckDisturbanceRate),
             UsesDisturbanceEstimate, "used with `controller.type: disturbance_adaptive`"),
      UsedIf(Checked(Vector("controller.disturbance.leakage", 3, "[0, 0, 1]", "1/s",
                            "leakage $\\sigma$, each 0 to 100; the vertical one must be positive "
                            "when the vertical rate is (a vertical force and a mass error are not "
                            "separable in hover)",
                            [](Scenario& s) { return s.disturbance_estimator.leakage.data(); }),
                     CheckDisturbanceLeakage),
             UsesDisturbanceEstimate, "used with `controller.type: disturbance_adaptive`"),
      UsedIf(AtMost(Positive("controller.disturbance.max_acceleration", "5", "m/s²",
                             "bound on every component of $\\hat\\delta$",
                             [](Scenario& s) -> double& {
                               return s.disturbance_estimator.max_acceleration;
                             }),
                    100.0),
             UsesDisturbanceEstimate, "used with `controller.type: disturbance_adaptive`"),
      UsedIf(Flag("controller.drag_compensation", "false",
                  "feed the modelled drag (`disturbance.drag.mu1`, `mu2`, in still air) forward",
                  [](Scenario& s) -> bool& { return s.drag_compensation; }),
             UsesDisturbanceEstimate, "used with `controller.type: disturbance_adaptive`"),
      UsedIf(Choice(
                 "controller.swing_reference", "`acceleration`",
                 "desired swing of the swing loop: `acceleration`, the payload's equilibrium "
                 "under $\\ddot p_d$ (leans into a turn), or `zero` (vertical, as printed)",
                 SwingReferenceNames,
                 [](const Scenario& s) { return static_cast<int>(s.swing_reference); },
                 [](Scenario& s, int i) { s.swing_reference = static_cast<SwingReference>(i); }),
             UsesDisturbanceEstimate, "used with `controller.type: disturbance_adaptive`"),
      Custom("controller.smc", "`tuning: match_var_param`", "",
             "the sliding-mode baseline's keys (used with `type: smc`), listed in "
             "[baseline.md](baseline.md) §6",
             sec::ReadSmc, sec::WriteSmc),
  };
}

// Drag and seed.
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
  };
}

// The rotors between the controllers and the plant.
std::vector<ScenarioKey> RotorKeys() {
  return {
      Section(
          "rotors", "absent: ideal actuators",
          "present: a `RotorMixer` between the controllers and the plant "
          "([real-conditions.md](real-conditions.md)); `summary.json` adds the "
          "thrust-to-weight ratio $4t_{max}/((m_q+m_p)g)$",
          [](Scenario& s) -> bool& { return s.rotors.enabled; }, sec::WriteThrustToWeight),
      Choice(
          "rotors.frame", "`x`", "`x` or `plus`", FrameNames,
          [](const Scenario& s) { return static_cast<int>(s.rotors.configuration.frame); },
          [](Scenario& s, int i) {
            s.rotors.configuration.frame = static_cast<RotorConfiguration::Frame>(i);
          }),
      AtMost(Positive("rotors.arm_length", "0.17", "m",
                      "typical 0.35-m-diagonal frame (the paper gives none)",
                      [](Scenario& s) -> double& { return s.rotors.configuration.arm_length; }),
             5.0),
      AtMost(
          Positive("rotors.yaw_coefficient", "0.016", "m",
                   "reaction torque per unit thrust, typical for 10-in. propellers",
                   [](Scenario& s) -> double& { return s.rotors.configuration.yaw_coefficient; }),
          1.0),
      Checked(Number("rotors.min_thrust", 0.0, kInf, "0", "N per rotor",
                     "$t_{min}$, below `max_thrust`",
                     [](Scenario& s) -> double& { return s.rotors.configuration.min_thrust; }),
              CheckMinThrust),
      AtMost(Positive("rotors.max_thrust", "6", "N per rotor",
                      "$t_{max}$; 6 N per rotor gives T/W 1.22 with 1 kg",
                      [](Scenario& s) -> double& { return s.rotors.configuration.max_thrust; }),
             1000.0),
      Number("rotors.time_constant", 0.0, 1.0, "0", "s",
             "first-order motor lag (0: none; at most 1)",
             [](Scenario& s) -> double& { return s.rotors.configuration.time_constant; }),
      Flag("rotors.freeze_estimator_when_saturated", "true",
           "the mass estimate is held while any rotor command is clipped",
           [](Scenario& s) -> bool& { return s.rotors.freeze_estimator_when_saturated; }),
  };
}

// Wind through the drag law.
std::vector<ScenarioKey> WindKeys() {
  return {
      Section(
          "wind", "absent: calm air",
          "present: a `WindModel`; the drag law acts on the velocity relative to the air",
          [](Scenario& s) -> bool& { return s.wind.enabled; }, nullptr),
      Vector("wind.mean", 3, "[0, 0, 0]", "m/s", "inertial",
             [](Scenario& s) { return s.wind.mean.data(); }),
      Checked(Vector("wind.turbulence.sigma", 3, "[0, 0, 0]", "m/s",
                     "Dryden intensities $\\sigma_{u,v,w}$ (zero: no turbulence)",
                     [](Scenario& s) { return s.wind.dryden.sigma.data(); }),
              CheckTurbulenceSigma),
      Checked(Vector("wind.turbulence.scale_length", 3, "[200, 200, 50]", "m", "$L_{u,v,w}$",
                     [](Scenario& s) { return s.wind.dryden.scale_length.data(); }),
              CheckScaleLength),
      // The mean wind carries the frozen field; at least 1 m/s (docs/real-conditions.md).
      Derived(Positive("wind.turbulence.airspeed", "max(1, \\|mean\\|)", "m/s",
                       "$V$ of the frozen-field (Taylor) hypothesis",
                       [](Scenario& s) -> double& { return s.wind.dryden.airspeed; }),
              [](const Scenario& s) { return std::max(1.0, s.wind.mean.norm()); }),
      Number("wind.turbulence.sample_period", 1e-4, 1.0, "0.01", "s", "white-noise samples",
             [](Scenario& s) -> double& { return s.wind.dryden.sample_period; }),
      Custom("wind.gusts", "none", "",
             "list of 1-cosine gusts `{start, duration, amplitude, direction}` (s, s, m/s, "
             "vector), starting before `duration`",
             sec::ReadGusts, sec::WriteGusts),
      Flag("wind.payload_drag.enabled", "false", "drag on the payload too, relative to the air",
           [](Scenario& s) -> bool& { return s.wind.payload_drag; }),
      Number("wind.payload_drag.mu1", 0.0, kInf, "0", "N s/m", "linear payload drag",
             [](Scenario& s) -> double& { return s.wind.payload_mu1; }),
      Number("wind.payload_drag.mu2", 0.0, kInf, "0.009", "N s²/m²",
             "a 0.2-m sphere: $\\tfrac12\\rho C_d A$ with ρ = 1.225 kg/m³, $C_d$ = 0.47",
             [](Scenario& s) -> double& { return s.wind.payload_mu2; }),
  };
}

// Sampled, noisy measurement and digital control.
std::vector<ScenarioKey> MeasurementKeys() {
  const char* kKalmanOnly = "only used with type: kalman";
  return {
      Section(
          "measurement", "absent: the exact state, continuously",
          "present: sampled, noisy measurement and digital control "
          "([measurement.md](measurement.md))",
          [](Scenario& s) -> bool& { return s.measurement.enabled; }, nullptr),
      Number("measurement.sample_period", 1e-4, 0.1, "0.005", "s",
             "sensor and controller period $h$ (1e-4 to 0.1)",
             [](Scenario& s) -> double& { return s.measurement.sensor.sample_period; }),
      Flag("measurement.hold_controls", "true",
           "thrust and torque held over a period (one period of computation delay)",
           [](Scenario& s) -> bool& { return s.measurement.hold_controls; }),
      Number("measurement.noise.position", 0.0, 1.0, "0", "m", "std dev per axis",
             [](Scenario& s) -> double& { return s.measurement.sensor.position_std; }),
      Number("measurement.noise.velocity", 0.0, 1.0, "0", "m/s", "std dev per axis",
             [](Scenario& s) -> double& { return s.measurement.sensor.velocity_std; }),
      Number("measurement.noise.attitude", 0.0, 0.2, "0", "rad",
             "std dev per component of the body-frame error rotation",
             [](Scenario& s) -> double& { return s.measurement.sensor.attitude_std; }),
      Number("measurement.noise.body_rates", 0.0, 1.0, "0", "rad/s", "std dev per body axis",
             [](Scenario& s) -> double& { return s.measurement.sensor.angular_velocity_std; }),
      Checked(Number("measurement.noise.swing", 0.0, 0.2, "0", "rad",
                     "std dev on α and β each; positive with the kalman swing estimator",
                     [](Scenario& s) -> double& { return s.measurement.sensor.swing_angle_std; }),
              CheckKalmanSwingNoise),
      UsedIf(Number("measurement.noise.swing_rate", 0.0, 1.0, "0", "rad/s",
                    "std dev on α̇ and β̇ each; not with the kalman swing estimator",
                    [](Scenario& s) -> double& { return s.measurement.sensor.swing_rate_std; }),
             MeasuredSwingRates,
             "not used with the kalman swing estimator (it estimates the rates)"),
      Choice(
          "measurement.swing_estimator.type", "`none`",
          "`none`: the measured swing angles and rates; `kalman`: a `SwingKalmanFilter` on "
          "the measured angles",
          SwingEstimatorNames,
          [](const Scenario& s) { return s.measurement.swing_kalman_filter ? 1 : 0; },
          [](Scenario& s, int i) { s.measurement.swing_kalman_filter = i == 1; }),
      UsedIf(Number("measurement.swing_estimator.process_noise", 0.0, 100.0, "0.01", "rad²/s³",
                    "$q$, white angular-acceleration intensity",
                    [](Scenario& s) -> double& { return s.measurement.process_noise; }),
             KalmanSwingEstimator, kKalmanOnly),
      UsedIf(Positive("measurement.swing_estimator.initial_angle_std", "0.05", "rad",
                      "prior std dev of α, β",
                      [](Scenario& s) -> double& { return s.measurement.initial_angle_std; }),
             KalmanSwingEstimator, kKalmanOnly),
      UsedIf(Positive("measurement.swing_estimator.initial_rate_std", "0.2", "rad/s",
                      "prior std dev of α̇, β̇",
                      [](Scenario& s) -> double& { return s.measurement.initial_rate_std; }),
             KalmanSwingEstimator, kKalmanOnly),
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
      AtMost(Positive("simulation.duration", "20", "s",
                      "not given by the paper (its figures span about 20 s)",
                      [](Scenario& s) -> double& { return s.duration; }),
             86400.0),
      Checked(Positive("simulation.log_period", "0.01", "s",
                       "rows of `trajectory.csv`; logging does not change the integration; at "
                       "most `duration`",
                       [](Scenario& s) -> double& { return s.log_period; }),
              CheckLogPeriod),
      Int("simulation.max_log_rows", 1, 100000000, "1000000",
          "bound on `duration / log_period + 1`, the rows of `trajectory.csv` held in memory "
          "(≈ 0.4 kB each): a typo such as `log_period: 1e-9` is refused instead of filling the "
          "memory",
          [](Scenario& s) -> long& { return s.max_log_rows; }),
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
      Number("simulation.min_event_interval", 0.0, 1.0, "1e-4", "s",
             "an event (the cable slackening or tightening, the payload landing or lifting off) "
             "that happens again sooner than this after its previous one stops the flight as "
             "chattering (exit 3)",
             [](Scenario& s) -> double& { return s.integrator.min_event_interval; }),
  };
}

std::vector<ScenarioKey> MakeKeys() {
  std::vector<ScenarioKey> keys = VehicleAndControllerKeys();
  for (const auto& part : {DisturbanceKeys(), RotorKeys(), WindKeys(), MeasurementKeys(),
                           TrajectoryAndSimulationKeys()}) {
    keys.insert(keys.end(), part.begin(), part.end());
  }
  return keys;
}

}  // namespace

const std::vector<ScenarioKey>& ScenarioKeys() {
  static const std::vector<ScenarioKey> keys = MakeKeys();
  return keys;
}

std::vector<std::string> SectionKeys(const std::string& section) {
  return SectionKeys(ScenarioKeys(), section);
}

void ReadKeys(const ConfigReader& r, const std::string& section, const std::string& base,
              Scenario* s) {
  ReadKeys(ScenarioKeys(), r, section, base, s);
}

void WriteKeys(const Scenario& s, nlohmann::json* j) { WriteKeys(ScenarioKeys(), s, j); }

std::string ScenarioKeysMarkdown() {
  std::ostringstream md;
  md << "| key | default | range | unit | source of the default |\n|---|---|---|---|---|\n";
  for (const ScenarioKey& k : ScenarioKeys()) {
    md << "| `" << k.path << "` | " << k.default_text << " | " << key::RangeText(k) << " | "
       << k.unit << " | " << k.description << " |\n";
  }
  return md.str();
}

}  // namespace slung
