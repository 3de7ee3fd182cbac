#pragma once

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "config/scenario.h"

namespace slung {

/// When a flight "completes" its scenario (docs/capacity.md): no SimulationError (slack cable,
/// non-finite state, solver failure), the position error ‖e_p‖ = ‖p_q − p_d‖ bounded, and a
/// finite final mass estimate.
struct CapacityCriteria {
  /// max_t ‖e_p(t)‖ ≤ ‖e_p(0)‖ + max_error_growth, m: the vehicle never strays more than this
  /// beyond where it started from the reference (a sagging or diverging flight fails).
  double max_error_growth = 1.0;
  /// ‖e_p(T)‖ ≤ max_final_error at the end of the scenario, m: it reached the task.
  double max_final_error = 0.1;
  /// Peak cable tension (summary.json's cable.peak_tension, the snatch load) ≤ this, N: what
  /// the cable and the hook are rated for. Infinite: no limit.
  double max_peak_tension = std::numeric_limits<double>::infinity();
};

/// Settings of FindPayloadCapacity.
struct CapacityOptions {
  /// Names, as on the CLI (default: the paper's controller and its baseline).
  std::vector<std::string> controllers = {"var_param", "smc"};
  /// Bracket of the bisection on payload.mass, kg. NaN max: the static hover bound
  /// 4 f_max / g − m_q (no heavier payload can hover).
  double mass_min = 0.05;
  double mass_max = std::numeric_limits<double>::quiet_NaN();
  double tolerance = 0.01;  ///< kg: bisection stops when high − low ≤ tolerance
  /// Extra flights at evenly spaced masses in [mass_min, capacity) that check monotonicity
  /// (a failure below the capacity is reported); 0: none.
  int check_points = 3;
  CapacityCriteria criteria;
  int jobs = 0;  ///< controllers searched in parallel; 0: hardware concurrency
  /// Called after every flight (serialised), with a one-line message.
  std::function<void(const std::string&)> progress;
};

/// One flight of the search.
struct CapacityFlight {
  double payload_mass = 0.0;  ///< kg
  bool completes = false;
  /// Empty if it completes; else the first criterion that failed, e.g. "slack cable ...",
  /// "max position error 2.31 m > 2.73 m".
  std::string reason;
  /// s: when it failed (the SimulationError's time, or when ‖e_p‖ first exceeded the bound, or
  /// the end for the final-error criterion); NaN if it completes.
  double failure_time = std::numeric_limits<double>::quiet_NaN();
  double simulated_time = 0.0;        ///< s
  double max_position_error = 0.0;    ///< m (up to the failure)
  double final_position_error = 0.0;  ///< m (NaN after a SimulationError)
  double final_mass_estimate = 0.0;   ///< kg
  double max_thrust = 0.0;            ///< N, produced (after the rotors)
  double peak_tension = 0.0;          ///< N, over every step and event (the snatch load)
  double saturated_fraction = 0.0;    ///< of the log samples with a clipped rotor command
};

/// The result of the search for one controller.
struct ControllerCapacity {
  std::string controller;
  /// The largest mass that completed with the next heavier tried mass failing within the
  /// tolerance; NaN if even mass_min fails.
  double capacity = std::numeric_limits<double>::quiet_NaN();
  /// The lightest failing mass of the final bracket; NaN if mass_max completes.
  double first_failing_mass = std::numeric_limits<double>::quiet_NaN();
  bool bracket_ok = false;  ///< mass_min completes and mass_max fails
  bool monotone = true;     ///< no check point below the capacity failed
  std::string note;         ///< why the bracket is not verified / where monotonicity broke
  double thrust_to_weight = std::numeric_limits<double>::quiet_NaN();  ///< at the capacity
  CapacityFlight at_capacity;                                          ///< the flight at `capacity`
  CapacityFlight above;                 ///< the flight at `first_failing_mass`
  std::vector<CapacityFlight> flights;  ///< every flight, in the order flown
};

/// Payload capacity of every controller for a scenario with rotors.
struct CapacityResult {
  std::string scenario;                 ///< Scenario::name
  double max_rotor_thrust = 0.0;        ///< f_max per rotor, N
  double max_total_thrust = 0.0;        ///< 4 f_max, N
  double quadrotor_mass = 0.0;          ///< m_q, kg
  double gravity = 0.0;                 ///< m/s²
  double static_hover_bound = 0.0;      ///< 4 f_max / g − m_q, kg
  double empty_thrust_to_weight = 0.0;  ///< 4 f_max / (m_q g)
  CapacityOptions options;              ///< as resolved (mass_max filled in)
  std::vector<ControllerCapacity> controllers;
};

/// Thrust-to-weight ratio 4 f_max / ((m_q + m_p) g) of the scenario's vehicle with payload m_p.
double ThrustToWeight(const Scenario& scenario, double payload_mass);

/// Flies `scenario` with `controller` and payload.mass = `payload_mass` and judges it by
/// `criteria`. Never throws SimulationError (it is a failed criterion).
CapacityFlight FlyCapacityFlight(const Scenario& scenario, ControllerType controller,
                                 double payload_mass, const CapacityCriteria& criteria);

/// Checks the scenario and the options and fills in the defaults (mass_max); throws
/// std::invalid_argument naming the key or option: a scenario without rotors ("capacity needs
/// rotors.max_thrust"), payload changes, an unknown controller, a bad bracket or tolerance.
CapacityOptions ResolveCapacityOptions(const Scenario& scenario, const CapacityOptions& options);

/// Bisection on payload.mass for each controller (in parallel; deterministic): options are
/// resolved by ResolveCapacityOptions (which throws for bad input).
CapacityResult FindPayloadCapacity(const Scenario& scenario, const CapacityOptions& options);

}  // namespace slung
