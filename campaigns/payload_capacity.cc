#include "campaigns/payload_capacity.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "closed_loop/scenario_runner.h"
#include "systems/simulation/simulation_error.h"

namespace slung {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Fmt(const char* format, double x) {
  if (!std::isfinite(x)) return "n/a";
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, x);
  return buffer;
}

nlohmann::json Number(double x) { return std::isfinite(x) ? nlohmann::json(x) : nullptr; }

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
    f->reason = "position error " + Fmt("%.3g", f->max_position_error) + " m exceeds ‖e_p(0)‖ + " +
                Fmt("%g", criteria.max_error_growth) + " = " + Fmt("%.3g", bound) + " m";
    f->failure_time = exceeded_at;
  } else if (!(f->final_position_error <= criteria.max_final_error)) {
    f->reason = "final position error " + Fmt("%.3g", f->final_position_error) + " m > " +
                Fmt("%g", criteria.max_final_error) + " m";
    f->failure_time = log.time(n - 1);
  } else if (!std::isfinite(f->final_mass_estimate)) {
    f->reason = "non-finite final mass estimate";
    f->failure_time = log.time(n - 1);
  } else {
    f->completes = true;
  }
}

// Runs task(i) for i in [0, n) on up to `jobs` threads; rethrows the lowest failed index.
void ParallelFor(int n, int jobs, const std::function<void(int)>& task) {
  std::vector<std::exception_ptr> errors(n);
  std::atomic<int> next{0};
  auto worker = [&]() {
    for (int i = next++; i < n; i = next++) {
      try {
        task(i);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  if (jobs <= 0) jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int threads = std::max(1, std::min(jobs, n));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

std::string FlightLine(const std::string& controller, const CapacityFlight& f) {
  return controller + " m_p = " + Fmt("%.4f", f.payload_mass) +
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
    r.note = "the lightest mass of the bracket (" + Fmt("%g", o.mass_min) +
             " kg) already fails: capacity below --min";
    r.above = low;
    r.first_failing_mass = low.payload_mass;
    return r;
  }
  CapacityFlight high = fly(o.mass_max);
  if (high.completes) {
    r.note = "the heaviest mass of the bracket (" + Fmt("%g", o.mass_max) +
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
      broken += (broken.empty() ? "" : "; ") + Fmt("%.4f", m) + " kg fails (" + f.reason + ")";
    }
  }
  if (!r.monotone) {
    r.note = "not monotone in mass: " + broken + " although " + Fmt("%.4f", r.capacity) +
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
        "rotors.max_thrust: 4 f_max = " + Fmt("%g", total) + " N cannot lift the empty vehicle (" +
        Fmt("%g", scenario.vehicle.quadrotor_mass * scenario.vehicle.gravity) + " N)");
  }
  CapacityOptions o = options;
  if (std::isnan(o.mass_max)) o.mass_max = bound;
  if (!(o.mass_min > 0.0) || !std::isfinite(o.mass_min)) {
    throw std::invalid_argument("--min: expected a payload mass > 0 kg, got " +
                                Fmt("%g", o.mass_min));
  }
  if (!(o.mass_max > o.mass_min) || !std::isfinite(o.mass_max)) {
    throw std::invalid_argument("--max: expected a payload mass > --min (" + Fmt("%g", o.mass_min) +
                                " kg), got " + Fmt("%g", o.mass_max));
  }
  if (!(o.tolerance > 0.0) || !std::isfinite(o.tolerance)) {
    throw std::invalid_argument("--tolerance: expected > 0 kg, got " + Fmt("%g", o.tolerance));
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

nlohmann::json CapacityToJson(const CapacityResult& r) {
  const auto flight = [](const CapacityFlight& f) {
    return nlohmann::json{{"payload_mass", f.payload_mass},
                          {"completes", f.completes},
                          {"reason", f.reason},
                          {"failure_time", Number(f.failure_time)},
                          {"simulated_time", f.simulated_time},
                          {"max_position_error", Number(f.max_position_error)},
                          {"final_position_error", Number(f.final_position_error)},
                          {"final_mass_estimate", Number(f.final_mass_estimate)},
                          {"max_thrust", Number(f.max_thrust)},
                          {"saturated_fraction", f.saturated_fraction}};
  };
  nlohmann::json controllers = nlohmann::json::array();
  for (const ControllerCapacity& c : r.controllers) {
    nlohmann::json flights = nlohmann::json::array();
    for (const CapacityFlight& f : c.flights) flights.push_back(flight(f));
    controllers.push_back({{"controller", c.controller},
                           {"capacity", Number(c.capacity)},
                           {"first_failing_mass", Number(c.first_failing_mass)},
                           {"thrust_to_weight_at_capacity", Number(c.thrust_to_weight)},
                           {"bracket_ok", c.bracket_ok},
                           {"monotone", c.monotone},
                           {"note", c.note},
                           {"at_capacity", flight(c.at_capacity)},
                           {"above", flight(c.above)},
                           {"flights", flights}});
  }
  const CapacityOptions& o = r.options;
  return {
      {"scenario", r.scenario},
      {"rotors",
       {{"max_thrust_per_rotor", r.max_rotor_thrust}, {"max_total_thrust", r.max_total_thrust}}},
      {"quadrotor_mass", r.quadrotor_mass},
      {"gravity", r.gravity},
      {"static_hover_bound", r.static_hover_bound},
      {"empty_thrust_to_weight", r.empty_thrust_to_weight},
      {"search",
       {{"mass_min", o.mass_min},
        {"mass_max", o.mass_max},
        {"tolerance", o.tolerance},
        {"check_points", o.check_points},
        {"max_error_growth", o.criteria.max_error_growth},
        {"max_final_error", o.criteria.max_final_error}}},
      {"controllers", controllers}};
}

std::string CapacityTable(const CapacityResult& r) {
  std::ostringstream out;
  char line[256];
  std::snprintf(line, sizeof(line), "%-10s %14s %10s %14s  %s\n", "controller", "capacity [kg]",
                "T/W", "next fails", "why the next mass failed");
  out << line;
  for (const ControllerCapacity& c : r.controllers) {
    std::string why = c.above.reason.empty()
                          ? "-"
                          : c.above.reason + " at t = " + Fmt("%.2f", c.above.failure_time) + " s";
    std::snprintf(line, sizeof(line), "%-10s %14s %10s %14s  %s\n", c.controller.c_str(),
                  Fmt("%.4f", c.capacity).c_str(), Fmt("%.3f", c.thrust_to_weight).c_str(),
                  Fmt("%.4f", c.first_failing_mass).c_str(), why.c_str());
    out << line;
    if (!c.note.empty()) out << "  note: " << c.note << "\n";
  }
  out << "static hover bound 4 f_max/g - m_q = " << Fmt("%.4f", r.static_hover_bound)
      << " kg; f_max = " << Fmt("%g", r.max_rotor_thrust)
      << " N per rotor; empty-vehicle T/W = " << Fmt("%.3f", r.empty_thrust_to_weight) << "\n";
  return out.str();
}

std::string CapacityMarkdown(const CapacityResult& r, const std::string& source) {
  const CapacityOptions& o = r.options;
  std::ostringstream md;
  md << "# Payload capacity: `" << r.scenario << "`\n\n";
  md << "Scenario `" << source << "`. Rotors: f_max = " << Fmt("%g", r.max_rotor_thrust)
     << " N per rotor (4 f_max = " << Fmt("%g", r.max_total_thrust)
     << " N), m_q = " << Fmt("%g", r.quadrotor_mass) << " kg, g = " << Fmt("%g", r.gravity)
     << " m/s². Static hover bound 4 f_max/g − m_q = **" << Fmt("%.4f", r.static_hover_bound)
     << " kg**; thrust-to-weight ratio of the empty vehicle 4 f_max/(m_q g) = "
     << Fmt("%.3f", r.empty_thrust_to_weight) << ".\n\n";
  md << "Bisection on payload.mass over [" << Fmt("%g", o.mass_min) << ", "
     << Fmt("%.4f", o.mass_max) << "] kg to " << Fmt("%g", o.tolerance)
     << " kg. A flight completes when it raises no simulation error (slack cable, non-finite "
        "state, solver failure), max ‖e_p‖ ≤ ‖e_p(0)‖ + "
     << Fmt("%g", o.criteria.max_error_growth) << " m, the final ‖e_p‖ ≤ "
     << Fmt("%g", o.criteria.max_final_error)
     << " m, and the final mass estimate is finite. Definitions: `docs/capacity.md`.\n\n";
  md << "| controller | capacity [kg] | T/W at capacity | next mass [kg] | why it failed | "
        "bracket | monotone |\n|---|---:|---:|---:|---|---|---|\n";
  for (const ControllerCapacity& c : r.controllers) {
    md << "| " << c.controller << " | " << Fmt("%.4f", c.capacity) << " | "
       << Fmt("%.3f", c.thrust_to_weight) << " | " << Fmt("%.4f", c.first_failing_mass) << " | "
       << (c.above.reason.empty()
               ? std::string("-")
               : c.above.reason + " (t = " + Fmt("%.2f", c.above.failure_time) + " s)")
       << " | " << (c.bracket_ok ? "verified" : "NOT verified") << " | "
       << (c.monotone ? "yes" : "**no**") << " |\n";
  }
  md << "\n";
  for (const ControllerCapacity& c : r.controllers) {
    if (!c.note.empty()) md << "- **" << c.controller << "**: " << c.note << "\n";
  }
  for (const ControllerCapacity& c : r.controllers) {
    md << "\n## " << c.controller << ": every flight\n\n"
       << "| m_p [kg] | result | max ‖e_p‖ [m] | final ‖e_p‖ [m] | m̂(T) [kg] | max thrust [N] "
          "| rotors saturated |\n|---:|---|---:|---:|---:|---:|---:|\n";
    for (const CapacityFlight& f : c.flights) {
      md << "| " << Fmt("%.4f", f.payload_mass) << " | "
         << (f.completes ? std::string("completes")
                         : "fails at t = " + Fmt("%.2f", f.failure_time) + " s: " + f.reason)
         << " | " << Fmt("%.4f", f.max_position_error) << " | "
         << Fmt("%.4f", f.final_position_error) << " | " << Fmt("%.4f", f.final_mass_estimate)
         << " | " << Fmt("%.2f", f.max_thrust) << " | " << Fmt("%.1f", 100.0 * f.saturated_fraction)
         << " % |\n";
    }
  }
  return md.str();
}

}  // namespace slung
