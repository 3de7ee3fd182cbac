#include "reports/capacity_report.h"

#include <cmath>
#include <sstream>

#include "common/string_format.h"

namespace slung {
namespace {

nlohmann::json Number(double x) { return std::isfinite(x) ? nlohmann::json(x) : nullptr; }

}  // namespace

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
                          {"peak_tension", Number(f.peak_tension)},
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
        {"max_final_error", o.criteria.max_final_error},
        {"max_peak_tension", std::isfinite(o.criteria.max_peak_tension)
                                 ? nlohmann::json(o.criteria.max_peak_tension)
                                 : nlohmann::json(nullptr)}}},
      {"controllers", controllers}};
}

std::string CapacityTable(const CapacityResult& r) {
  std::ostringstream out;
  out << StrFormat("%-10s %14s %10s %14s  %s\n", "controller", "capacity [kg]", "T/W", "next fails",
                   "why the next mass failed");
  for (const ControllerCapacity& c : r.controllers) {
    std::string why =
        c.above.reason.empty()
            ? "-"
            : c.above.reason + " at t = " + FormatFinite("%.2f", c.above.failure_time) + " s";
    out << StrFormat("%-10s %14s %10s %14s  %s\n", c.controller.c_str(),
                     FormatFinite("%.4f", c.capacity).c_str(),
                     FormatFinite("%.3f", c.thrust_to_weight).c_str(),
                     FormatFinite("%.4f", c.first_failing_mass).c_str(), why.c_str());
    if (!c.note.empty()) out << "  note: " << c.note << "\n";
  }
  out << "static hover bound 4 f_max/g - m_q = " << FormatFinite("%.4f", r.static_hover_bound)
      << " kg; f_max = " << FormatFinite("%g", r.max_rotor_thrust)
      << " N per rotor; empty-vehicle T/W = " << FormatFinite("%.3f", r.empty_thrust_to_weight)
      << "\n";
  return out.str();
}

std::string CapacityMarkdown(const CapacityResult& r, const std::string& source) {
  const CapacityOptions& o = r.options;
  std::ostringstream md;
  md << "# Payload capacity: `" << r.scenario << "`\n\n";
  md << "Scenario `" << source << "`. Rotors: f_max = " << FormatFinite("%g", r.max_rotor_thrust)
     << " N per rotor (4 f_max = " << FormatFinite("%g", r.max_total_thrust)
     << " N), m_q = " << FormatFinite("%g", r.quadrotor_mass)
     << " kg, g = " << FormatFinite("%g", r.gravity)
     << " m/s². Static hover bound 4 f_max/g − m_q = **"
     << FormatFinite("%.4f", r.static_hover_bound)
     << " kg**; thrust-to-weight ratio of the empty vehicle 4 f_max/(m_q g) = "
     << FormatFinite("%.3f", r.empty_thrust_to_weight) << ".\n\n";
  md << "Bisection on payload.mass over [" << FormatFinite("%g", o.mass_min) << ", "
     << FormatFinite("%.4f", o.mass_max) << "] kg to " << FormatFinite("%g", o.tolerance)
     << " kg. A flight completes when it raises no simulation error (slack cable, non-finite "
        "state, solver failure), max ‖e_p‖ ≤ ‖e_p(0)‖ + "
     << FormatFinite("%g", o.criteria.max_error_growth) << " m, the final ‖e_p‖ ≤ "
     << FormatFinite("%g", o.criteria.max_final_error) << " m"
     << (std::isfinite(o.criteria.max_peak_tension)
             ? ", the peak cable tension ≤ " + FormatFinite("%g", o.criteria.max_peak_tension) +
                   " N"
             : std::string())
     << ", and the final mass estimate is finite. Definitions: `docs/capacity.md`.\n\n";
  md << "| controller | capacity [kg] | T/W at capacity | next mass [kg] | why it failed | "
        "bracket | monotone |\n|---|---:|---:|---:|---|---|---|\n";
  for (const ControllerCapacity& c : r.controllers) {
    md << "| " << c.controller << " | " << FormatFinite("%.4f", c.capacity) << " | "
       << FormatFinite("%.3f", c.thrust_to_weight) << " | "
       << FormatFinite("%.4f", c.first_failing_mass) << " | "
       << (c.above.reason.empty()
               ? std::string("-")
               : c.above.reason + " (t = " + FormatFinite("%.2f", c.above.failure_time) + " s)")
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
      md << "| " << FormatFinite("%.4f", f.payload_mass) << " | "
         << (f.completes
                 ? std::string("completes")
                 : "fails at t = " + FormatFinite("%.2f", f.failure_time) + " s: " + f.reason)
         << " | " << FormatFinite("%.4f", f.max_position_error) << " | "
         << FormatFinite("%.4f", f.final_position_error) << " | "
         << FormatFinite("%.4f", f.final_mass_estimate) << " | "
         << FormatFinite("%.2f", f.max_thrust) << " | "
         << FormatFinite("%.1f", 100.0 * f.saturated_fraction) << " % |\n";
    }
  }
  return md.str();
}

}  // namespace slung
