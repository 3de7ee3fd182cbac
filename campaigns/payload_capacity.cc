#include "campaigns/payload_capacity.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <stdexcept>

#include "closed_loop/scenario_runner.h"
#include "common/parallel_for.h"
#include "common/string_format.h"
#include "systems/simulation/simulation_error.h"

namespace slung {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Judges a finished log against the criteria.
void Judge(const TimeSeries& log, const CapacityCriteria& criteria, CapacityFlight* f) {
  const int n = log.size();
  if (n == 0) {
    f->reason = "empty log";
    return;
  }
  const int c[3] = {log.ColumnIndex("x"), log.ColumnIndex("y"), log.ColumnIndex("z")};
  const int d[3] = {log.ColumnIndex("x_d"), log.ColumnIndex("y_d"), log.ColumnIndex("z_d")};
  const auto error = [&](int k) {
    double s = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double e = log.value(k, c[i]) - log.value(k, d[i]);
      s += e * e;
    }
    return std::sqrt(s);
  };
  const double bound = error(0) + criteria.max_error_growth;
  double exceeded_at = kNaN;
  for (int k = 0; k < n; ++k) {
    const double e = error(k);
    if (!std::isfinite(e)) {
      f->max_position_error = kNaN;
      exceeded_at = log.time(k);
      break;
    }
    f->max_position_error = std::max(f->max_position_error, e);
    if (e > bound && !std::isfinite(exceeded_at)) exceeded_at = log.time(k);
  }
  f->final_position_error = error(n - 1);
  const int m_hat = log.ColumnIndex("m_hat");
  f->final_mass_estimate = log.value(n - 1, m_hat);
  const int produced = log.ColumnIndex("thrust_produced");
  const int thrust = produced >= 0 ? produced : log.ColumnIndex("thrust");
  f->max_thrust = log.Column(thrust).maxCoeff();
  const int saturated = log.ColumnIndex("rotor_saturated");
  if (saturated >= 0) {
    f->saturated_fraction = (log.Column(saturated).array() > 0.5).cast<double>().mean();
  }
  if (std::isfinite(exceeded_at)) {
    f->reason = "position error " + FormatFinite("%.3g", f->max_position_error) +
                " m exceeds ‖e_p(0)‖ + " + FormatFinite("%g", criteria.max_error_growth) + " = " +
                FormatFinite("%.3g", bound) + " m";
    f->failure_time = exceeded_at;
  } else if (!(f->final_position_error <= criteria.max_final_error)) {
    f->reason = "final position error " + FormatFinite("%.3g", f->final_position_error) + " m > " +
                FormatFinite("%g", criteria.max_final_error) + " m";
    f->failure_time = log.time(n - 1);
  } else if (!std::isfinite(f->final_mass_estimate)) {
    f->reason = "non-finite final mass estimate";
    f->failure_time = log.time(n - 1);
  } else {
    f->completes = true;
  }
}

std::string FlightLine(const std::string& controller, const CapacityFlight& f) {
  return controller + " m_p = " + FormatFinite("%.4f", f.payload_mass) +
         " kg: " + (f.completes ? std::string("completes") : "fails (" + f.reason + ")");
}

ControllerCapacity Search(const Scenario& scenario, const std::string& controller,
                          const CapacityOptions& o,
                          const std::function<void(const std::string&)>& report) {
  ControllerCapacity r;
  r.controller = controller;
  const auto fly = [&](double m) {
    CapacityFlight f = FlyCapacityFlight(scenario, *ParseControllerType(controller), m, o.criteria);
    r.flights.push_back(f);
    report(FlightLine(controller, f));
    return f;
  };
  CapacityFlight low = fly(o.mass_min);
  if (!low.completes) {
    r.note = "the lightest mass of the bracket (" + FormatFinite("%g", o.mass_min) +
             " kg) already fails: capacity below --min";
    r.above = low;
    r.first_failing_mass = low.payload_mass;
    return r;
  }
  CapacityFlight high = fly(o.mass_max);
  if (high.completes) {
    r.note = "the heaviest mass of the bracket (" + FormatFinite("%g", o.mass_max) +
             " kg) still completes: the capacity is at least that";
    r.capacity = high.payload_mass;
    r.at_capacity = high;
    r.thrust_to_weight = ThrustToWeight(scenario, r.capacity);
    return r;
  }
  r.bracket_ok = true;
  while (high.payload_mass - low.payload_mass > o.tolerance) {
    const CapacityFlight mid = fly(0.5 * (low.payload_mass + high.payload_mass));
    (mid.completes ? low : high) = mid;
  }
  r.capacity = low.payload_mass;
  r.first_failing_mass = high.payload_mass;
  r.at_capacity = low;
  r.above = high;
  r.thrust_to_weight = ThrustToWeight(scenario, r.capacity);
  // Monotonicity: evenly spaced masses strictly between mass_min and the capacity.
  std::string broken;
  for (int i = 1; i <= o.check_points; ++i) {
    const double m = o.mass_min + (r.capacity - o.mass_min) * i / (o.check_points + 1.0);
    const CapacityFlight f = fly(m);
    if (!f.completes) {
      r.monotone = false;
      broken +=
          (broken.empty() ? "" : "; ") + FormatFinite("%.4f", m) + " kg fails (" + f.reason + ")";
    }
  }
  if (!r.monotone) {
    r.note = "not monotone in mass: " + broken + " although " + FormatFinite("%.4f", r.capacity) +
             " kg completes; the capacity is the bisection's, not the largest mass below which "
             "every flight completes";
  }
  return r;
}

}  // namespace

double ThrustToWeight(const Scenario& scenario, double payload_mass) {
  return 4.0 * scenario.rotors.configuration.max_thrust /
         ((scenario.vehicle.quadrotor_mass + payload_mass) * scenario.vehicle.gravity);
}

CapacityFlight FlyCapacityFlight(const Scenario& scenario, ControllerType controller,
                                 double payload_mass, const CapacityCriteria& criteria) {
  Scenario s = scenario;
  s.controller = controller;
  s.vehicle.payload_mass = payload_mass;
  CapacityFlight f;
  f.payload_mass = payload_mass;
  try {
    const FlightResult result = RunScenario(s);
    f.simulated_time = result.simulated_time;
    Judge(result.log, criteria, &f);
    f.peak_tension = result.cable.at("peak_tension").get<double>();
    if (f.completes && !(f.peak_tension <= criteria.max_peak_tension)) {
      f.completes = false;
      f.reason = "peak tension " + FormatFinite("%.3g", f.peak_tension) + " N > " +
                 FormatFinite("%g", criteria.max_peak_tension) + " N";
      f.failure_time = result.cable.at("peak_tension_time").get<double>();
    }
  } catch (const SimulationError& e) {
    f.reason = e.cause();
    f.failure_time = e.time();
    f.simulated_time = e.time();
    f.final_position_error = kNaN;
    f.final_mass_estimate = kNaN;
  }
  return f;
}

CapacityOptions ResolveCapacityOptions(const Scenario& scenario, const CapacityOptions& options) {
  if (!scenario.rotors.enabled) {
    throw std::invalid_argument(
        "capacity needs rotors.max_thrust (a thrust limit): the scenario has no rotors section");
  }
  if (!scenario.payload_changes.empty()) {
    throw std::invalid_argument(
        "payload.changes: capacity varies payload.mass and does not support payload changes");
  }
  if (options.controllers.empty()) throw std::invalid_argument("--controllers: none given");
  for (const std::string& c : options.controllers) {
    if (!ParseControllerType(c)) {
      std::string valid;
      for (const std::string& name : ControllerTypeNames())
        valid += (valid.empty() ? "" : ", ") + name;
      throw std::invalid_argument("--controllers: unknown controller '" + c + "' (valid: " + valid +
                                  ")");
    }
  }
  const double total = 4.0 * scenario.rotors.configuration.max_thrust;
  const double bound = total / scenario.vehicle.gravity - scenario.vehicle.quadrotor_mass;
  if (!(bound > 0.0)) {
    throw std::invalid_argument(
        "rotors.max_thrust: 4 f_max = " + FormatFinite("%g", total) +
        " N cannot lift the empty vehicle (" +
        FormatFinite("%g", scenario.vehicle.quadrotor_mass * scenario.vehicle.gravity) + " N)");
  }
  CapacityOptions o = options;
  if (std::isnan(o.mass_max)) o.mass_max = bound;
  if (!(o.mass_min > 0.0) || !std::isfinite(o.mass_min)) {
    throw std::invalid_argument("--min: expected a payload mass > 0 kg, got " +
                                FormatFinite("%g", o.mass_min));
  }
  if (!(o.mass_max > o.mass_min) || !std::isfinite(o.mass_max)) {
    throw std::invalid_argument("--max: expected a payload mass > --min (" +
                                FormatFinite("%g", o.mass_min) + " kg), got " +
                                FormatFinite("%g", o.mass_max));
  }
  if (!(o.tolerance > 0.0) || !std::isfinite(o.tolerance)) {
    throw std::invalid_argument("--tolerance: expected > 0 kg, got " +
                                FormatFinite("%g", o.tolerance));
  }
  if (o.check_points < 0 || o.check_points > 100) {
    throw std::invalid_argument("--check-points: expected 0 to 100, got " +
                                std::to_string(o.check_points));
  }
  if (!(o.criteria.max_error_growth > 0.0) || !std::isfinite(o.criteria.max_error_growth)) {
    throw std::invalid_argument("--max-error-growth: expected > 0 m");
  }
  if (!(o.criteria.max_final_error > 0.0) || !std::isfinite(o.criteria.max_final_error)) {
    throw std::invalid_argument("--final-error: expected > 0 m");
  }
  if (!(o.criteria.max_peak_tension > 0.0)) {
    throw std::invalid_argument("--max-snatch-load: expected > 0 N");
  }
  return o;
}

CapacityResult FindPayloadCapacity(const Scenario& scenario, const CapacityOptions& options) {
  CapacityResult r;
  r.options = ResolveCapacityOptions(scenario, options);
  const CapacityOptions& o = r.options;
  r.scenario = scenario.name;
  r.max_rotor_thrust = scenario.rotors.configuration.max_thrust;
  r.max_total_thrust = 4.0 * r.max_rotor_thrust;
  r.quadrotor_mass = scenario.vehicle.quadrotor_mass;
  r.gravity = scenario.vehicle.gravity;
  r.static_hover_bound = r.max_total_thrust / r.gravity - r.quadrotor_mass;
  r.empty_thrust_to_weight = ThrustToWeight(scenario, 0.0);
  std::mutex mutex;
  const auto report = [&](const std::string& message) {
    if (!options.progress) return;
    std::lock_guard<std::mutex> lock(mutex);
    options.progress(message);
  };
  r.controllers.resize(o.controllers.size());
  ParallelFor(static_cast<int>(o.controllers.size()), o.jobs,
              [&](int i) { r.controllers[i] = Search(scenario, o.controllers[i], o, report); });
  return r;
}

}  // namespace slung
