#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "config/design_config.h"
#include "design/gain_schedule_design.h"
#include "stability/full_loop_matrix.h"
#include "systems/actuators/rotor_mixer.h"
#include "systems/framework/time_series.h"

namespace slung {

/// The rotors a design checks a scenario's flights against: its `rotors:` section, or that
/// section's defaults (X frame, 0.17 m arms, 0–6 N per rotor) for a scenario with ideal
/// actuators.
RotorConfiguration DesignRotors(const Scenario& scenario);

/// Min and max over a flight log's samples of the four rotor thrusts t = M⁻¹ [f; τ] that the
/// commanded thrust f (`thrust`) and torque τ (`tau_x`, `tau_y`, `tau_z`) ask of `rotors`'
/// mixer, before clipping, N. Commands inside [min_thrust, max_thrust] are produced exactly.
Eigen::Vector2d RotorThrustRange(const TimeSeries& log, const RotorConfiguration& rotors);

/// The nominal model of `scenario` for the full-loop checks (vehicle, attitude loop;
/// docs/stability.md §13), the controller assuming the true cable length and vehicle mass.
FullLoopParameters NominalFullLoop(const Scenario& scenario);

/// max Re λ of the full loop with attitude dynamics (FullHoverLoopMatrix) of `schedule` over
/// the payload masses × true cable lengths × attitude natural frequencies given (the
/// controller keeps `nominal`'s L̂ and m̂_q), 1/s.
double MaxFullLoopAbscissa(const GainSchedule& schedule, const std::vector<double>& masses,
                           const std::vector<double>& cable_lengths,
                           const std::vector<double>& attitude_frequencies,
                           const FullLoopParameters& nominal);

/// The constraints of DESIGN.yaml beyond the stability grid and the total thrust, each a value
/// that is ≤ 0 when met (docs/design.md):
/// - `rotor_limits` (N): max over flights of how far a rotor command leaves [t_min, t_max];
/// - `reference` (relative): max over channels (and cases) of IAE / IAE_ref − 1 − tolerance;
/// - `continuum`: −1 when the continuum certificate passes, +1 when not (pass/fail);
/// - `model_uncertainty` (1/s): MaxFullLoopAbscissa + σ over the mass grid, 5 cable lengths
///   across the range and 8 attitude frequencies from the lowest to 3000 rad/s;
/// - `moving_estimate`: −(certified margin of the Lyapunov function, normalised by λ_max(P))
///   of the worst block, +1 when none is found.
/// Flight-based values are +t_max (rotors) and +1 (reference) for a schedule that was not
/// flown or whose flights failed; the guarantees +1 for a loop unstable on the grid.
class DesignConstraints {
 public:
  /// Flies the reference schedule (config.reference_schedule) on the objective's cases.
  DesignConstraints(const DesignConfig& config, int jobs);

  /// Whether the config enables any of these constraints.
  static bool AnyEnabled(const DesignConfig& config);

  /// The names of the enabled constraints, in the order Evaluate returns them.
  const std::vector<std::string>& names() const { return names_; }
  /// The values for `schedule`, given its evaluation so far (flights and grid abscissa).
  std::vector<ConstraintValue> Evaluate(const GainSchedule& schedule,
                                        const ScheduleEvaluation& evaluation) const;
  /// The reference schedule's flights (empty without the reference constraint).
  const std::vector<FlightCaseResult>& reference_cases() const { return reference_cases_; }

 private:
  double RotorValue(const ScheduleEvaluation& e) const;
  double ReferenceValue(const ScheduleEvaluation& e) const;
  double ContinuumValue(const GainSchedule& schedule) const;
  double UncertaintyValue(const GainSchedule& schedule) const;
  double MovingEstimateValue(const GainSchedule& schedule) const;

  const DesignConfig& config_;
  std::vector<std::string> names_;
  std::vector<FlightCaseResult> reference_cases_;
  std::vector<double> uncertainty_masses_, cable_lengths_, attitude_frequencies_;
};

}  // namespace slung
