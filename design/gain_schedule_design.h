#pragma once

#include <Eigen/Dense>
#include <functional>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "config/design_config.h"
#include "systems/controllers/knot_gain_schedule.h"
#include "systems/estimators/disturbance_estimator.h"

namespace slung {

/// Maps the decision vector of a design to a KnotGainSchedule: x holds log(gain) of every
/// non-fixed KnotGain at every knot (knot-major), then log(k_m) if k_m is designed, then (for a
/// disturbance_adaptive design) log of every non-fixed DisturbanceGain. Log gains keep every
/// gain positive and make COBYLA's steps relative.
class ScheduleParametrization {
 public:
  explicit ScheduleParametrization(const DesignConfig& config);

  int size() const { return static_cast<int>(lower_.size()); }
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }
  /// The config's initial gains (the same at every knot).
  Eigen::VectorXd Initial() const;
  KnotGainSchedule ToSchedule(const Eigen::VectorXd& x) const;
  /// The disturbance estimator's rates and leakages at x (x and y share theirs; fixed gains at
  /// their value). For a var_param design, the config's (unused) initial values.
  DisturbanceEstimatorParameters ToDisturbance(const Eigen::VectorXd& x) const;
  /// x for `schedule` sampled at the knots, clamped into the bounds (fixed gains ignored); the
  /// disturbance gains at their initial values.
  Eigen::VectorXd FromSchedule(const GainSchedule& schedule) const;
  /// Names of the entries of x, e.g. "kpl@0.4", "km", "rate_xy".
  std::vector<std::string> Names() const;

 private:
  int DisturbanceOffset() const { return size() - static_cast<int>(free_disturbance_.size()); }

  DesignConfig config_;
  std::vector<int> free_gains_;  // KnotGain indices that are designed
  bool km_free_ = false;
  std::vector<int> free_disturbance_;  // DisturbanceGain indices that are designed
  Eigen::VectorXd lower_, upper_;
};

/// max over `masses` of the spectral abscissa of A2 (eq. 70, derived form) for the schedule's
/// gains at each mass, 1/s. Uses the x–β, y–α and z blocks (their spectra make up A2's).
double MaxSpectralAbscissa(const GainSchedule& schedule, const std::vector<double>& masses,
                           double cable_length, double gravity);

/// max over `masses` of the spectral abscissa of the 14-state disturbance-adaptive loop
/// (DisturbanceAdaptiveClosedLoopMatrix, docs/disturbance.md §7: A2 with m̂ − m_p and δ̂ as
/// states) for the schedule's gains at each mass, 1/s.
double MaxDisturbanceAdaptiveAbscissa(const GainSchedule& schedule,
                                      const std::vector<double>& masses, const Scenario& nominal,
                                      const DisturbanceEstimatorParameters& disturbance);

/// The disturbance estimator at the config's initial (for a fixed gain: its) rates and leakages.
DisturbanceEstimatorParameters InitialDisturbanceGains(const DesignConfig& config);

/// The design's stability-grid abscissa over `masses`: A2's (MaxSpectralAbscissa) for a
/// var_param design, the disturbance-adaptive loop's with `disturbance` for the other, 1/s.
double DesignAbscissa(const GainSchedule& schedule, const DesignConfig& config,
                      const DisturbanceEstimatorParameters& disturbance,
                      const std::vector<double>& masses);

/// `scenarios` with the disturbance estimator's rates and leakages of `disturbance` (the rest of
/// each scenario's estimator, and every var_param scenario, unchanged).
std::vector<Scenario> WithDisturbanceGains(std::vector<Scenario> scenarios,
                                           const DisturbanceEstimatorParameters& disturbance);

/// What the flights of one schedule gave.
struct FlightCaseResult {
  std::string scenario;
  double payload_mass = 0.0;                                              ///< kg
  Eigen::Matrix<double, 5, 1> iae = Eigen::Matrix<double, 5, 1>::Zero();  ///< x, y, z, α, β
  double max_thrust = 0.0;                                                ///< N, over the samples
  /// Extremes over the samples of the four rotor thrusts the commanded thrust and torque ask of
  /// the scenario's mixer, unclipped (RotorThrustRange, design/design_constraints.h), N.
  double min_rotor_thrust = std::numeric_limits<double>::quiet_NaN();
  double max_rotor_thrust = std::numeric_limits<double>::quiet_NaN();
  bool failed = false;  ///< SimulationError (the message is in `failure`)
  std::string failure;
  /// The flight's work in evaluations of the closed loop (right-hand sides plus log samples):
  /// only to order the next evaluation's flights (FlyCases); no output reports it.
  double work = 0.0;
};

/// One constraint of DESIGN.yaml beyond the stability grid and the total thrust
/// (design/design_constraints.h): feasible when value ≤ 0.
struct ConstraintValue {
  std::string name;  ///< "rotor_limits", "reference", "continuum", "model_uncertainty", …
  double value = std::numeric_limits<double>::infinity();
  bool ok() const { return value <= 0.0; }
};

class DesignConstraints;

/// One evaluation of a schedule: simulated IAE, thrust and the stability constraint.
struct ScheduleEvaluation {
  double objective = std::numeric_limits<double>::infinity();     ///< Σ weight·IAE
  double max_abscissa = std::numeric_limits<double>::infinity();  ///< over the dense grid, 1/s
  double max_thrust = std::numeric_limits<double>::infinity();    ///< N
  bool simulation_failed = false;
  bool stability_ok = false;  ///< max_abscissa ≤ −σ
  bool thrust_ok = false;     ///< max_thrust ≤ f_max
  /// The config's further constraints (DesignConstraints::names() order).
  std::vector<ConstraintValue> constraints;
  bool constraints_ok() const {
    for (const ConstraintValue& c : constraints) {
      if (!c.ok()) return false;
    }
    return true;
  }
  bool feasible() const {
    return !simulation_failed && stability_ok && thrust_ok && constraints_ok();
  }
  std::vector<FlightCaseResult> cases;
};

/// Flies `scenarios` with the schedule (each scenario's own payload mass when `masses` is
/// empty, else every scenario at every mass), on up to `jobs` threads. Results are in
/// (scenario, mass) order and do not depend on `jobs`. The mass estimate starts from each
/// scenario's initial_mass_estimate (the paper's m̂(0) = 0). With `rotor_thrust` the flights
/// also record the torques and give the rotor range (slower: the full log); without it
/// min_rotor_thrust and max_rotor_thrust are NaN. `expected_work` (one per case, in result
/// order, e.g. the `work` of an earlier evaluation; ignored unless its size is the number of
/// cases) starts the cases longest first, so that the threads finish together; it changes only
/// the order in which they run, never a result.
std::vector<FlightCaseResult> FlyCases(const GainSchedule& schedule,
                                       const std::vector<Scenario>& scenarios,
                                       const std::vector<double>& masses, double log_period,
                                       int jobs, bool rotor_thrust = false,
                                       std::span<const double> expected_work = {});

/// Evaluates a schedule against a design's objective and constraints. The stability
/// constraint is checked first; a schedule that violates it is not flown (its objective stays
/// +inf), since an unstable linear loop makes a meaningless, and often failing, flight.
/// `constraints` evaluates the config's further constraints (built here when null, which flies
/// the reference schedule again: pass one to evaluate many schedules). A disturbance_adaptive
/// design flies and certifies `disturbance`'s rates and leakages (the config's initial ones
/// when null). `expected_work` orders the flights as in FlyCases (pass the `work` of the
/// previous evaluation's cases).
ScheduleEvaluation EvaluateSchedule(const GainSchedule& schedule, const DesignConfig& config,
                                    int jobs, const DesignConstraints* constraints = nullptr,
                                    const DisturbanceEstimatorParameters* disturbance = nullptr,
                                    std::span<const double> expected_work = {});

/// Progress of a design run, reported after every evaluation.
struct DesignProgress {
  std::string stage;       ///< "start", "smooth", "global", "local"
  int evaluations = 0;     ///< simulation-based evaluations so far
  double objective = 0.0;  ///< of this evaluation
  bool feasible = false;
  double max_abscissa = 0.0;  ///< of this evaluation, 1/s
  double max_thrust = 0.0;    ///< of this evaluation, N (inf if not flown)
  /// The further constraint of this evaluation with the largest value ("" if none).
  std::string worst_constraint;
  double worst_constraint_value = 0.0;
  double best_objective = std::numeric_limits<double>::infinity();  ///< best feasible so far
  bool have_feasible = false;
};

struct DesignOptions {
  int jobs = 0;  ///< threads per evaluation; 0: std::thread::hardware_concurrency()
  std::function<void(const DesignProgress&)> progress;
};

/// The outcome of a design run.
struct DesignResult {
  bool feasible = false;  ///< a feasible schedule was found (else `schedule` is the start)
  std::unique_ptr<KnotGainSchedule> schedule;
  /// disturbance_adaptive: the designed rates and leakages that go with `schedule`.
  DisturbanceEstimatorParameters disturbance;
  ScheduleEvaluation evaluation;        ///< of `schedule`
  ScheduleEvaluation start_evaluation;  ///< of the start point
  Eigen::VectorXd x;                    ///< decision vector of `schedule`
  int evaluations = 0;                  ///< simulation-based evaluations
  double smooth_cost_start = 0.0;       ///< H2 cost of the smooth stage at its start
  double smooth_cost = 0.0;             ///< and at its result (NaN if not run)
  std::string smooth_status;            ///< Ipopt's return status
  std::string local_status;             ///< NLopt's result code of the local stage
};

/// The smooth stage's cost: the mean over `masses` of trace(P) with
/// (A2 + σI)ᵀ P + P (A2 + σI) = −I (eq. 81 shifted by the margin), i.e. the H2 norm² of the
/// margin-shifted loop from every initial-state direction. It is finite iff every A2 has
/// spectral abscissa < −σ, so minimising it keeps the margin as a barrier. +inf otherwise.
double SmoothStageCost(const GainSchedule& schedule, const std::vector<double>& masses,
                       double margin, double cable_length, double gravity);

}  // namespace slung
