#pragma once

#include <Eigen/Dense>
#include <array>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "config/controller_type.h"
#include "config/key_table.h"
#include "config/scenario.h"
#include "systems/controllers/knot_gain_schedule.h"

namespace slung {

/// The gains a design tabulates at every mass knot (x and y share their gains by symmetry).
enum class KnotGain : int { kKpqXy = 0, kKpqZ, kKdqXy, kKdqZ, kKpl, kKdl };
inline constexpr int kNumKnotGains = 6;
/// YAML names of the knot gains, in KnotGain order.
inline constexpr std::array<const char*, kNumKnotGains> kKnotGainNames = {
    "kpq_xy", "kpq_z", "kdq_xy", "kdq_z", "kpl", "kdl"};

/// The disturbance-adaptive controller's gains a design can set (one value for all masses; x
/// and y share theirs): the adaptation rates c and leakages σ of the force estimate
/// (docs/disturbance.md §2–§3).
enum class DisturbanceGain : int { kRateXy = 0, kRateZ, kLeakageXy, kLeakageZ };
inline constexpr int kNumDisturbanceGains = 4;
/// YAML names of the disturbance gains (`parametrisation.disturbance.*`), in DisturbanceGain
/// order.
inline constexpr std::array<const char*, kNumDisturbanceGains> kDisturbanceGainNames = {
    "rate_xy", "rate_z", "leakage_xy", "leakage_z"};

/// Range and start value of one designed gain (the same range at every knot). A fixed gain is
/// held at `initial` and is not a decision variable. Units: 1/s² (kpq, kpl), 1/s (kdq, kdl),
/// kg·s/m for k_m (eq. 69 corrected: dm̂/dt = k_m u_q,z).
struct GainRange {
  double min = 0.0;
  double max = 0.0;
  double initial = 0.0;
  bool fixed = false;
};

/// A gain-schedule design problem (DESIGN.yaml; docs/design.md gives the schema and defaults).
struct DesignConfig {
  std::string source;  ///< file the config came from (messages)
  std::string name = "design";

  // Parametrisation.
  std::vector<double> knots = {0.0, 0.4, 0.8, 1.2};  ///< payload-mass knots, kg
  KnotGainSchedule::Interpolation interpolation = KnotGainSchedule::Interpolation::kMonotoneCubic;
  /// Per-knot gains, KnotGain order; the defaults bracket Table 2 (K_pq = diag(1, 1, 6),
  /// K_dq ≈ 3, 7, K_pL ≈ 3.2, K_dL ≈ 2).
  std::array<GainRange, kNumKnotGains> gains = {
      GainRange{0.2, 10.0, 1.0}, GainRange{1.0, 30.0, 6.0}, GainRange{0.5, 15.0, 3.0},
      GainRange{1.0, 20.0, 7.0}, GainRange{0.1, 20.0, 2.0}, GainRange{0.1, 15.0, 1.5}};
  /// The estimator gain (one for all masses), fixed at Table 2's 1/3 by default.
  GainRange km = {1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0, true};
  /// The controller the design flies and certifies: var_param (A2) or disturbance_adaptive
  /// (the 14-state loop with m̂ and δ̂; its disturbance gains below join the decision vector).
  ControllerType controller = ControllerType::kVarParam;
  /// disturbance_adaptive: c_xy, c_z, σ_xy, σ_z in DisturbanceGain order, 1/s. By default only
  /// the horizontal rate is designed: a horizontal leakage leaves a steady offset, and a
  /// vertical rate only acts on transients (σ_z > 0 is required with it).
  std::array<GainRange, kNumDisturbanceGains> disturbance = {
      GainRange{0.05, 5.0, 1.0}, GainRange{0.0, 0.0, 0.0, true}, GainRange{0.0, 0.0, 0.0, true},
      GainRange{1.0, 1.0, 1.0, true}};

  // Objective: Σ over scenarios × masses of Σ_channel weight · IAE (x, y, z, α, β).
  std::vector<std::string> scenario_files;
  std::vector<Scenario> scenarios;  ///< loaded; payload mass and schedule are replaced
  std::vector<double> masses = {0.1, 0.4, 0.7, 1.0, 1.2};  ///< true payload masses, kg
  Eigen::Matrix<double, 5, 1> weights = Eigen::Matrix<double, 5, 1>::Ones();
  double log_period = 0.01;  ///< s, sampling of the flights for IAE and peak thrust

  // Constraints.
  double margin = 0.1;  ///< σ, 1/s: max Re λ(A2(m)) ≤ −σ on the stability grid
  double stability_mass_min = 0.0;
  double stability_mass_max = 1.5;
  double stability_mass_step = 0.01;  ///< kg
  double max_thrust = 30.0;           ///< N, total thrust over every simulated flight
  /// Each flight's commanded thrust and torques through its scenario's rotor mixer (the
  /// `rotors:` section, or its defaults for a scenario with ideal actuators) stay within
  /// [min_thrust, max_thrust] per rotor.
  bool rotor_limits = false;
  /// No channel's IAE worse than a reference schedule's on the objective's cases.
  bool reference_enabled = false;
  std::string reference_file;                              ///< resolved path
  std::shared_ptr<const GainSchedule> reference_schedule;  ///< loaded
  bool reference_each_case = true;   ///< per (case, channel); false: per channel summed
  double reference_tolerance = 0.0;  ///< allowed relative excess, ≥ 0
  /// The continuum certificate of A2 over [stability_mass_min, max] with margin σ.
  bool continuum = false;
  /// The full loop with attitude dynamics keeps margin σ for every true cable length in
  /// [cable_min, cable_max] and attitude bandwidth ≥ attitude_frequency.
  bool uncertainty_enabled = false;
  double uncertainty_cable_min = 1.0;          ///< m
  double uncertainty_cable_max = 1.0;          ///< m
  double uncertainty_attitude_frequency = 30;  ///< rad/s, the lowest bandwidth tolerated
  double uncertainty_mass_step = 0.1;          ///< kg, grid over the stability interval
  /// A Lyapunov function of A2(m̂(t)) over the stability interval with decay σ: a common P
  /// (any rate) when moving_rate is infinite, else P(m) with |dm̂/dt| ≤ moving_rate.
  bool moving_enabled = false;
  double moving_rate = std::numeric_limits<double>::infinity();  ///< kg/s

  // Start point: "smooth" (the Ipopt H2 stage from `initial`), "initial" (the config's
  // initial gains), or a schedule file sampled at the knots.
  std::string start = "smooth";
  std::string start_file;  ///< resolved path when `start` is a file

  // Stages.
  bool smooth_enabled = true;
  long smooth_max_iterations = 60;
  double smooth_mass_step = 0.1;  ///< kg, grid of the H2 cost
  bool global_enabled = false;
  long global_max_evaluations = 200;
  long seed = 1;
  long local_max_evaluations = 600;
  double local_initial_step = 0.3;  ///< COBYLA's initial step in log-gain space
  double local_xtol_rel = 1e-4;

  // Comparison cases for the summary (e.g. the paper's four scenarios, flown as written).
  std::vector<std::string> report_files;
  std::vector<Scenario> report_scenarios;

  /// The dense grid stability_mass_min : step : max (max included).
  std::vector<double> StabilityMasses() const;
};

/// One key of DESIGN.yaml (config/key_table.h).
using DesignKey = ConfigKey<DesignConfig>;
/// Every key of DESIGN.yaml, in the order of docs/design.md; each section of the reader
/// accepts exactly the keys listed under it.
const KeyTable<DesignConfig>& DesignKeys();
/// The key table of docs/design.md (header included).
std::string DesignKeysMarkdown();

/// Loads DESIGN.yaml. Throws ConfigError naming the file, key and expected value or range.
/// Relative file names inside resolve against the config file's directory.
DesignConfig LoadDesignConfig(const std::string& path);
/// Same from text; `base_directory` resolves relative file names.
DesignConfig ParseDesignConfig(const std::string& yaml_text, const std::string& source,
                               const std::string& base_directory = ".");

}  // namespace slung
