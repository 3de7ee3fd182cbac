#include "reports/real_conditions_report.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <numbers>
#include <sstream>

#include "analysis/gnuplot.h"
#include "common/atomic_file.h"
#include "common/parallel_for.h"
#include "systems/simulation/simulation_error.h"

namespace slung {
namespace {

std::string Format(double value, int digits) {
  if (!std::isfinite(value)) return "—";
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(digits);
  out << value;
  return out.str();
}

std::vector<double> ToVector(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

// What a scenario switches on, in words, for the table.
std::string Conditions(const Scenario& s) {
  std::vector<std::string> parts;
  if (s.wind.enabled) {
    std::string w = "wind " + Format(s.wind.mean.norm(), 1) + " m/s";
    if (s.wind.dryden.sigma.maxCoeff() > 0.0) {
      w += ", Dryden σ = (" + Format(s.wind.dryden.sigma[0], 2) + ", " +
           Format(s.wind.dryden.sigma[1], 2) + ", " + Format(s.wind.dryden.sigma[2], 2) + ") m/s";
    }
    if (!s.wind.gusts.empty()) w += ", " + std::to_string(s.wind.gusts.size()) + " gust(s)";
    if (s.wind.payload_drag) w += ", drag on the payload";
    parts.push_back(w);
  }
  if (s.rotors.enabled) {
    const RotorConfiguration& c = s.rotors.configuration;
    const double weight = (s.vehicle.quadrotor_mass + s.vehicle.payload_mass) * s.vehicle.gravity;
    std::string r = "rotors ≤ " + Format(c.max_thrust, 1) + " N each (T/W " +
                    Format(4.0 * c.max_thrust / weight, 2) + ")";
    if (c.time_constant > 0.0) r += ", lag " + Format(1000.0 * c.time_constant, 0) + " ms";
    if (s.rotors.freeze_estimator_when_saturated) r += ", m̂ held while saturated";
    parts.push_back(r);
  }
  if (!s.payload_changes.empty()) {
    std::string p = "payload " + Format(s.vehicle.payload_mass, 2) + " kg";
    for (const Scenario::PayloadChange& c : s.payload_changes) {
      p += c.release
               ? ", released at " + Format(c.time, 0) + " s (hook " + Format(c.mass, 2) + " kg)"
               : " → " + Format(c.mass, 2) + " kg at " + Format(c.time, 0) + " s";
    }
    parts.push_back(p);
  }
  if (s.payload_on_ground) {
    parts.push_back("payload " + Format(s.vehicle.payload_mass, 2) +
                    " kg on the ground, picked up");
  }
  if (s.measurement.enabled) {
    const MeasurementSpec& m = s.measurement;
    std::string text = "sensors at " + Format(1.0 / m.sensor.sample_period, 0) + " Hz";
    if (m.sensor.swing_angle_std > 0.0) {
      text +=
          ", swing noise " + Format(m.sensor.swing_angle_std * 180.0 / std::numbers::pi, 2) + "°";
    }
    if (m.swing_kalman_filter) text += ", swing Kalman filter";
    if (m.hold_controls) text += ", held controls";
    parts.push_back(text);
  }
  if (parts.empty()) return "the paper's conditions";
  std::string out;
  for (size_t i = 0; i < parts.size(); ++i) out += (i ? "; " : "") + parts[i];
  return out;
}

// The true payload mass over the log times (steps at the scenario's changes).
std::vector<double> TrueMass(const Scenario& s, const std::vector<double>& t) {
  std::vector<double> m(t.size());
  for (size_t k = 0; k < t.size(); ++k) {
    double mass = s.vehicle.payload_mass;
    for (const Scenario::PayloadChange& c : s.payload_changes) {
      if (t[k] >= c.time) mass = c.mass;
    }
    m[k] = mass;
  }
  return m;
}

// The intervals in which the cable was slack (in the air or on the ground), from the mode
// changes of summary.json's "cable".
std::vector<std::pair<double, double>> SlackIntervals(const FlightResult& result) {
  std::vector<std::pair<double, double>> intervals;
  if (result.cable.is_null()) return intervals;
  bool slack = false;
  double since = 0.0;
  for (const nlohmann::json& change : result.cable["mode_changes"]) {
    const std::string mode = change["mode"].get<std::string>();
    const bool now = mode == "slack" || mode == "on_ground_slack";
    const double t = change["time"].get<double>();
    if (now && !slack) since = t;
    if (!now && slack) intervals.emplace_back(since, t);
    slack = now;
  }
  if (slack) intervals.emplace_back(since, result.simulated_time);
  return intervals;
}

bool HasCableEvents(const FlightResult& result) {
  return !result.cable.is_null() && !result.cable["mode_changes"].empty();
}

std::vector<Figure> Panels(const RealConditionsFlight& f) {
  const TimeSeries& log = f.result.log;
  const std::vector<double>& t = log.times();
  const TimeSeries errors = TrackingErrors(log);
  std::vector<Figure> panels;
  Figure position{"position error", "t [s]", "p - p_d [m]", {}};
  for (const char* axis : {"e_x", "e_y", "e_z"}) {
    position.series.push_back({axis, t, ToVector(errors.Column(axis))});
  }
  panels.push_back(position);
  Figure swing{"swing", "t [s]", "angle [deg]", {}};
  const double deg = 180.0 / std::numbers::pi;
  for (const char* channel : {"alpha", "beta"}) {
    swing.series.push_back({channel, t, ToVector(deg * log.Column(channel))});
  }
  if (f.scenario.measurement.enabled) {
    for (const char* channel : {"alpha_seen", "beta_seen"}) {
      swing.series.push_back(
          {std::string(channel) + " (controller)", t, ToVector(deg * log.Column(channel))});
    }
  }
  panels.push_back(swing);
  Figure mass{"payload mass", "t [s]", "mass [kg]", {}};
  mass.series.push_back({"estimate", t, ToVector(log.Column("m_hat"))});
  mass.series.push_back({"true", t, TrueMass(f.scenario, t)});
  panels.push_back(mass);
  Figure thrust{"thrust", "t [s]", "thrust [N]", {}};
  thrust.series.push_back({"commanded", t, ToVector(log.Column("thrust"))});
  if (f.scenario.rotors.enabled) {
    thrust.series.push_back({"produced", t, ToVector(log.Column("thrust_produced"))});
    thrust.series.push_back(
        {"limit 4 f_max",
         {t.front(), t.back()},
         std::vector<double>(2, 4.0 * f.scenario.rotors.configuration.max_thrust)});
  }
  panels.push_back(thrust);
  if (f.scenario.wind.enabled) {
    Figure wind{"wind", "t [s]", "wind [m/s]", {}};
    for (const char* channel : {"wind_x", "wind_y", "wind_z"}) {
      wind.series.push_back({channel, t, ToVector(log.Column(channel))});
    }
    panels.push_back(wind);
  }
  if (HasCableEvents(f.result)) {
    Figure tension{"cable tension (slack shaded)", "t [s]", "tension [N]", {}};
    tension.series.push_back({"tension", t, ToVector(log.Column("tension"))});
    tension.shaded = SlackIntervals(f.result);
    panels.push_back(tension);
  }
  return panels;
}

// The flights whose cable went slack or rested on the ground: summary.json's "cable".
void CableEventsTable(const std::vector<RealConditionsFlight>& flights, std::ostringstream& md) {
  std::ostringstream rows;
  for (const RealConditionsFlight& f : flights) {
    if (!f.failure.empty() || !HasCableEvents(f.result)) continue;
    const nlohmann::json& c = f.result.cable;
    rows << "| `" << f.scenario.name << "` | " << c["slack_intervals"].get<int>() << " | "
         << Format(c["slack_time"].get<double>(), 3) << " | "
         << Format(c["peak_tension"].get<double>(), 2) << " at "
         << Format(c["peak_tension_time"].get<double>(), 3) << " s | "
         << Format(f.scenario.vehicle.payload_mass * f.scenario.vehicle.gravity, 2) << " | "
         << c["impacts"].get<int>() << " | " << Format(c["impact_energy"].get<double>(), 3)
         << " |\n";
  }
  if (rows.str().empty()) return;
  md << "\nCable events (docs/model.md §8): the flights whose cable went slack or whose payload "
        "rested on the ground. The peak tension is over every integrator step and event, so it "
        "includes the tension right after a snatch; the payload's weight m_p g is for scale. "
        "The figures show the tension with the slack intervals shaded.\n\n"
        "| scenario | slack intervals | slack time [s] | peak tension [N] | m_p g [N] | impacts | "
        "energy dissipated [J] |\n|---|---:|---:|---:|---:|---:|---:|\n"
     << rows.str();
}

}  // namespace

const std::vector<std::string>& RealConditionsExampleNames() {
  static const std::vector<std::string> names = {"gusty-wind",
                                                 "payload-pickup-release",
                                                 "thrust-limited-heavy-payload",
                                                 "noisy-sensors",
                                                 "fast-descent-slack",
                                                 "pickup-from-ground",
                                                 "release-mid-flight",
                                                 "gust-slack"};
  return names;
}

std::string FlyAndMeasure(const Scenario& scenario, FlightResult* result, RunMetrics* metrics) {
  try {
    *result = RunScenario(scenario);
    MetricsOptions options;
    options.payload_mass = scenario.final_payload_mass();
    *metrics = ComputeRunMetrics(result->log, options);
  } catch (const SimulationError& e) {
    return e.what();
  }
  return "";
}

std::vector<RealConditionsFlight> RunRealConditions(
    const std::vector<std::string>& files, int jobs,
    const std::function<void(const std::string&)>& progress) {
  std::vector<RealConditionsFlight> flights(files.size());
  for (size_t i = 0; i < files.size(); ++i) {
    flights[i].file = files[i];
    flights[i].scenario = LoadScenario(files[i]);  // bad input stops before any flight
  }
  std::mutex mutex;
  ParallelFor(static_cast<int>(flights.size()), jobs, [&](int i) {
    RealConditionsFlight& f = flights[i];
    f.failure = FlyAndMeasure(f.scenario, &f.result, &f.metrics);
    if (progress) {
      std::lock_guard<std::mutex> lock(mutex);
      progress("conditions: " + f.scenario.name + (f.failure.empty() ? " done" : " FAILED"));
    }
  });
  return flights;
}

ReportSection RealConditionsSection(const std::vector<RealConditionsFlight>& flights,
                                    const std::string& directory, bool figures) {
  ReportSection section;
  section.title = kRealConditionsTitle;
  std::ostringstream md;
  md << "The paper flies ideal actuators in calm air with a perfectly measured swing and a fixed "
        "payload. These flights use the parameter-adaptive controller with Table 2 under the "
        "conditions a real vehicle meets (docs/real-conditions.md, docs/measurement.md): "
        "Dryden turbulence and gusts acting through the drag law, a payload picked up and "
        "released in flight, rotors with a thrust limit and motor lag, and sampled noisy "
        "sensors with a swing Kalman filter. Each row is one scenario file from "
        "examples/scenarios/ (run it alone with `slung simulate FILE`).\n\n";
  md << "| scenario | conditions | IAE x, y, z [m s] | final ‖e_p‖ [m] | peak swing [deg] | "
        "m̂(T) / m_p [kg] | peak thrust [N] | saturated [% of time] |\n";
  md << "|---|---|---|---|---|---|---|---|\n";
  const double deg = 180.0 / std::numbers::pi;
  for (const RealConditionsFlight& f : flights) {
    md << "| `" << f.scenario.name << "` | " << Conditions(f.scenario) << " | ";
    if (!f.failure.empty()) {
      md << "failed: " << f.failure << " | | | | | |\n";
      continue;
    }
    const RunMetrics& m = f.metrics;
    const TimeSeries& log = f.result.log;
    const double final_error =
        std::sqrt(m.x.final_error * m.x.final_error + m.y.final_error * m.y.final_error +
                  m.z.final_error * m.z.final_error);
    const Eigen::VectorXd saturated = log.Column("rotor_saturated");
    md << Format(m.x.iae, 3) << ", " << Format(m.y.iae, 3) << ", " << Format(m.z.iae, 3) << " | "
       << Format(final_error, 4) << " | " << Format(m.peak_swing * deg, 2) << " | "
       << Format(m.final_mass_estimate, 3) << " / " << Format(f.scenario.final_payload_mass(), 3)
       << " | " << Format(log.Column("thrust_produced").maxCoeff(), 1);
    if (f.scenario.rotors.enabled) {
      md << " of " << Format(4.0 * f.scenario.rotors.configuration.max_thrust, 1);
    }
    md << " | " << Format(100.0 * saturated.mean(), 1) << " |\n";
  }
  md << "\nHow to read it: the peak thrust is what reached the plant (the rotors' total when "
        "they are modelled); \"saturated\" counts log samples with a rotor command clipped. "
        "With `rotors.freeze_estimator_when_saturated` the mass estimate is held while the "
        "rotors are saturated, so it approaches the true mass from below instead of winding up "
        "(tests/closed_loop/real_conditions_test.cc measures the wind-up without the freeze). In "
        "the noisy-sensor flight the controller never sees the true swing: the figure shows the "
        "filter's estimate next to it.\n";
  CableEventsTable(flights, md);

  if (figures) {
    if (!IsGnuplotAvailable()) {
      md << "\nFigures skipped: gnuplot (" << GnuplotExecutable() << ") is not available.\n";
    } else {
      std::filesystem::create_directories(std::filesystem::path(directory) / "figures");
      for (const RealConditionsFlight& f : flights) {
        if (!f.failure.empty()) continue;
        const std::string relative = "figures/conditions-" + f.scenario.name + ".png";
        PngOptions options;
        options.columns = 2;
        options.panel_height = 260;
        options.title = f.scenario.name;
        try {
          RenderPng(Panels(f), (std::filesystem::path(directory) / relative).string(), options);
          section.figures.push_back(
              {relative, "`" + f.scenario.name + "`: " + Conditions(f.scenario) + "."});
        } catch (const GnuplotError& e) {
          md << "\nFigure of `" << f.scenario.name << "` skipped: gnuplot failed (" << e.what()
             << ").\n";
        }
      }
    }
  }
  section.markdown = md.str();
  return section;
}

ReportSection SkippedRealConditionsSection(const std::string& reason) {
  return {kRealConditionsTitle, "Skipped: " + reason + ".\n", {}};
}

}  // namespace slung
