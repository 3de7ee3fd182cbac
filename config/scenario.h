#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "config/controller_type.h"
#include "systems/actuators/rotor_mixer.h"
#include "systems/baseline/sliding_mode_design.h"
#include "systems/controllers/gain_schedule.h"
#include "systems/controllers/swing_reference.h"
#include "systems/disturbances/wind_model.h"
#include "systems/estimators/disturbance_estimator.h"
#include "systems/estimators/swing_kalman_filter.h"
#include "systems/plant/slung_load_parameters.h"
#include "systems/sensors/state_sensor.h"
#include "systems/simulation/simulator.h"
#include "systems/trajectories/helix_trajectory.h"
#include "systems/trajectories/minimum_jerk_trajectory.h"

namespace slung {

/// The desired trajectory of a scenario.
struct TrajectorySpec {
  enum class Type { kSetPoint, kHelix, kMinimumJerk };
  Type type = Type::kSetPoint;
  Eigen::Vector3d set_point = Eigen::Vector3d::Ones();  // Sec. IV-A: p_d = [1, 1, 1] m
  HelixParameters helix;                                // Sec. IV-B
  std::vector<Waypoint> waypoints;
};

/// The sliding-mode baseline (controller.type: smc) and its reference input shaper
/// (docs/baseline.md gives the law, how every default was chosen, and the shaper design).
struct SmcSpec {
  /// true: the design is MatchVarParamAtHover of the gain schedule at design_mass (the SMC gets
  /// the var-param controller's linearised closed loop at hover); false: `design` as given.
  bool match_var_param = true;
  double design_mass = 0.75;  // kg: the middle of the paper's payload range [0.5, 1]
  SlidingModeDesign design;   // manual design (its switching_gain is used in both modes)
  enum class Shaper { kNone, kZv, kZvd, kZvdd };
  Shaper shaper = Shaper::kZvd;
  /// Mode the shaper cancels; NaN: the SMC's closed-loop swing mode (ω_s, ζ_s).
  double shaper_frequency = std::numeric_limits<double>::quiet_NaN();  // rad/s
  double shaper_damping = std::numeric_limits<double>::quiet_NaN();
  double shaper_max_sample_period = 0.01;  // s; SuggestShaperSamplePeriod's upper bound
};

/// The rotors between the controller and the plant (`rotors:`; absent: ideal actuators, the
/// paper's case). docs/real-conditions.md.
struct RotorSpec {
  bool enabled = false;
  RotorConfiguration configuration;
  /// Hold the mass estimate while any rotor command is clipped (no wind-up of m̂).
  bool freeze_estimator_when_saturated = true;
};

/// Wind through the drag law (`wind:`; absent: calm air, the paper's case). The turbulence
/// seed comes from Scenario::seed. docs/real-conditions.md.
struct WindSpec {
  bool enabled = false;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();  // m/s, inertial
  DrydenParameters dryden;                         // sigma zero: no turbulence
  std::vector<Gust> gusts;
  /// Drag on the payload too, relative to the air (quadratic, a 0.2-m sphere by default).
  bool payload_drag = false;
  double payload_mu1 = 0.0;    // N s/m
  double payload_mu2 = 0.009;  // N s²/m²: ½ ρ C_d A, ρ 1.225, C_d 0.47, A = π 0.1²
};

/// Sampled, noisy measurement and digital control (`measurement:`; absent: the controllers see
/// the true state continuously, the paper's case). The noise seed comes from Scenario::seed.
/// docs/measurement.md.
struct MeasurementSpec {
  bool enabled = false;
  /// Sample period (5 ms by default, a 200-Hz flight controller), noise standard deviations
  /// (zero by default: sample-and-hold only).
  StateSensorParameters sensor = {.sample_period = 0.005};
  /// kalman: the swing angles and rates the controllers see come from a SwingKalmanFilter
  /// on the measured angles (the measured rates are not used); none: the measured ones.
  bool swing_kalman_filter = false;
  double process_noise = 0.01;      // q, rad²/s³
  double initial_angle_std = 0.05;  // rad
  double initial_rate_std = 0.2;    // rad/s
  /// The controllers' thrust and torque are sampled and held at the sensor's period (one
  /// period of computation delay).
  bool hold_controls = true;
};

/// Everything one flight needs: vehicle, payload, initial state, controller, disturbance,
/// trajectory and integration settings. Defaults are the paper's values where it gives one
/// (docs/scenarios.md lists each key, its default and where the default comes from).
struct Scenario {
  std::string name = "scenario";
  SlungLoadParameters vehicle;  // includes the true payload mass (at t = 0)

  /// Payload mass changes in flight (pick-up, release): at `time` the true mass becomes `mass`
  /// (the payload keeps its position and velocity). Times strictly increasing, in (0, duration).
  /// With `release` the payload detaches: what stays on the cable is the hook, `hook_mass`.
  struct PayloadChange {
    double time = 0.0;  // s
    double mass = 0.0;  // kg (the hook's mass after a release)
    bool release = false;
  };
  std::vector<PayloadChange> payload_changes;
  /// The payload starts resting on the ground (at vehicle.ground_height, straight below the
  /// vehicle) instead of hanging from a taut cable (docs/model.md §8).
  bool payload_on_ground = false;
  /// Mass left on the cable by a release (the hook), kg.
  double hook_mass = 0.05;
  /// The mass estimate is held while the cable is slack (a load-cell flag).
  bool hold_estimate_when_slack = true;
  /// The true payload mass at the end of the flight.
  double final_payload_mass() const {
    return payload_changes.empty() ? vehicle.payload_mass : payload_changes.back().mass;
  }

  // Initial state.
  Eigen::Vector3d initial_position = Eigen::Vector3d::Zero();
  Eigen::Vector3d initial_velocity = Eigen::Vector3d::Zero();
  Eigen::Vector2d initial_swing = Eigen::Vector2d::Zero();           // α, β, rad
  Eigen::Vector2d initial_swing_rate = Eigen::Vector2d::Zero();      // α̇, β̇, rad/s
  Eigen::Vector4d initial_quaternion = Eigen::Vector4d(1, 0, 0, 0);  // w, x, y, z
  Eigen::Vector3d initial_body_rates = Eigen::Vector3d::Zero();

  // Controller.
  ControllerType controller = ControllerType::kVarParam;
  std::string gain_schedule_file;                      // empty: the paper's Table 2
  std::shared_ptr<const GainSchedule> gain_schedule;   // resolved
  double initial_mass_estimate = 0.0;                  // kg; the payload is unknown
  double max_mass_estimate = 2.0;                      // kg; the estimate is clamped to [0, max]
  Eigen::Vector3d heading = Eigen::Vector3d(1, 0, 0);  // b_1d
  double attitude_natural_frequency = 30.0;            // rad/s (docs/controllers.md)
  double attitude_damping_ratio = 0.9;
  SmcSpec smc;  // used when controller == ControllerType::kSmc
  /// The force estimator and drag feedforward of controller.type disturbance_adaptive
  /// (docs/disturbance.md).
  DisturbanceEstimatorParameters disturbance_estimator;
  bool drag_compensation = false;  // feed the modelled drag (μ1, μ2) forward
  /// The swing loop's desired swing (docs/disturbance.md §10).
  SwingReference swing_reference = SwingReference::kAcceleration;

  // Disturbance (eq. 94).
  bool drag_enabled = true;
  double drag_mu1 = 0.172;
  double drag_mu2 = 0.0025;

  // Real conditions (docs/real-conditions.md), all off by default.
  RotorSpec rotors;
  WindSpec wind;
  MeasurementSpec measurement;
  /// Seeds every random part of the flight (wind turbulence, sensor noise): the same seed
  /// gives the same flight; campaigns set it per flight.
  uint64_t seed = 1;

  TrajectorySpec trajectory;

  // Simulation.
  double duration = 20.0;       // s
  double log_period = 0.01;     // s
  long max_log_rows = 1000000;  // bound on duration / log_period + 1 (docs/scenarios.md)
  SimulatorConfig integrator;
};

/// Loads and validates a scenario file. Throws ConfigError naming the file, the key and the
/// expected range for a missing file, malformed YAML, an unknown key (with the nearest valid
/// one), a wrong type or an out-of-range value.
Scenario LoadScenario(const std::string& path);
/// Same from YAML text; relative paths inside resolve against `base_directory`.
Scenario ParseScenario(const std::string& yaml_text, const std::string& source,
                       const std::string& base_directory = ".");
/// The resolved scenario: every parameter actually used.
nlohmann::json ScenarioToJson(const Scenario& scenario);

}  // namespace slung
