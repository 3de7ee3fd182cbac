#include "reports/wind_comparison_report.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <numbers>
#include <sstream>

#include "analysis/gnuplot.h"
#include "common/parallel_for.h"
#include "config/scenario_overlay.h"
#include "reports/real_conditions_report.h"

namespace slung {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
// s: where a tracking case's zoomed panels start (the helix's transient is over by then).
constexpr double kTrackingZoomStart = 8.0;

std::string Format(double value, int digits) {
  if (!std::isfinite(value)) return "—";
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(digits);
  out << value;
  return out.str();
}

std::string Scientific(double value) {
  if (!std::isfinite(value)) return "—";
  std::ostringstream out;
  out.setf(std::ios::scientific);
  out.precision(2);
  out << value;
  return out.str();
}

double FinalError(const RunMetrics& m) {
  return std::sqrt(m.x.final_error * m.x.final_error + m.y.final_error * m.y.final_error +
                   m.z.final_error * m.z.final_error);
}

// ‖e_p‖ and the swing angle from the vertical, acos(cos α cos β), over the log.
void ErrorAndSwing(const TimeSeries& log, std::vector<double>* error, std::vector<double>* swing) {
  const TimeSeries e = TrackingErrors(log);
  const Eigen::VectorXd ex = e.Column("e_x"), ey = e.Column("e_y"), ez = e.Column("e_z");
  const Eigen::VectorXd a = log.Column("alpha"), b = log.Column("beta");
  error->resize(log.size());
  swing->resize(log.size());
  for (int k = 0; k < log.size(); ++k) {
    (*error)[k] = std::sqrt(ex[k] * ex[k] + ey[k] * ey[k] + ez[k] * ez[k]);
    (*swing)[k] = kRadToDeg * std::acos(std::clamp(std::cos(a[k]) * std::cos(b[k]), -1.0, 1.0));
  }
}

}  // namespace

std::vector<Figure> WindComparisonPanels(const std::vector<WindComparisonFlight>& flights) {
  std::vector<Figure> panels;
  for (size_t i = 0; i < flights.size(); ++i) {
    const WindComparisonFlight& first = flights[i];
    if (i > 0 && flights[i - 1].file == first.file) continue;
    Figure error{first.scenario.name + ": position error", "t [s]", "|e_p| [m]", {}};
    Figure swing{first.scenario.name + ": swing from the vertical", "t [s]", "swing [deg]", {}};
    error.y_min = 0.0;  // both are magnitudes: no headroom below zero
    swing.y_min = 0.0;
    // Each flight keeps its colour in the zoomed row: the line type of its place in this one.
    std::vector<int> line_type(flights.size(), 0);
    for (size_t j = i; j < flights.size() && flights[j].file == first.file; ++j) {
      const WindComparisonFlight& f = flights[j];
      if (!f.failure.empty()) continue;
      std::vector<double> e, s;
      ErrorAndSwing(f.result.log, &e, &s);
      line_type[j] = static_cast<int>(error.series.size()) + 1;
      error.series.push_back({WindComparisonLabel(f), f.result.log.times(), e, line_type[j]});
      swing.series.push_back({WindComparisonLabel(f), f.result.log.times(), s, line_type[j]});
    }
    panels.push_back(error);
    panels.push_back(swing);
    if (first.scenario.trajectory.type == TrajectorySpec::Type::kSetPoint) continue;
    // A tracking case: the disturbance-adaptive flights once the transient is over, in mm, where
    // the swing references differ (on the full scale the proportional laws' offset hides them).
    Figure zoom{first.scenario.name +
                    ": disturbance_adaptive, t >= " + Format(kTrackingZoomStart, 0) + " s",
                "t [s]",
                "|e_p| [mm]",
                {}};
    Figure lean{first.scenario.name +
                    ": disturbance_adaptive swing, t >= " + Format(kTrackingZoomStart, 0) + " s",
                "t [s]",
                "swing [deg]",
                {}};
    zoom.y_min = 0.0;
    lean.y_min = 0.0;
    for (size_t j = i; j < flights.size() && flights[j].file == first.file; ++j) {
      const WindComparisonFlight& f = flights[j];
      if (!f.failure.empty() || f.controller != "disturbance_adaptive") continue;
      std::vector<double> e, s;
      ErrorAndSwing(f.result.log, &e, &s);
      PlotSeries ze{WindComparisonLabel(f), {}, {}, line_type[j]};
      PlotSeries ls{WindComparisonLabel(f), {}, {}, line_type[j]};
      const std::vector<double>& t = f.result.log.times();
      for (size_t k = 0; k < t.size(); ++k) {
        if (t[k] < kTrackingZoomStart) continue;
        ze.x.push_back(t[k]);
        ze.y.push_back(1e3 * e[k]);
        ls.x.push_back(t[k]);
        ls.y.push_back(s[k]);
      }
      zoom.series.push_back(std::move(ze));
      lean.series.push_back(std::move(ls));
    }
    panels.push_back(zoom);
    panels.push_back(lean);
  }
  return panels;
}

const std::vector<std::string>& WindComparisonExampleNames() {
  static const std::vector<std::string> names = {"steady-wind-disturbance-adaptive", "gusty-wind",
                                                 "helix-steady-wind"};
  return names;
}

const std::vector<std::vector<std::string>>& WindComparisonTrackingVariants() {
  static const std::vector<std::vector<std::string>> variants = {
      {"controller.drag_compensation=true"},
      {"controller.drag_compensation=true", "controller.swing_reference=zero"}};
  return variants;
}

std::string WindComparisonLabel(const WindComparisonFlight& flight) {
  std::string label = flight.controller;
  for (const std::string& set : flight.sets) {
    label += ", " + set.substr(set.find('.') + 1);  // "drag_compensation=true"
  }
  return label;
}

const std::vector<std::string>& WindComparisonControllers() {
  static const std::vector<std::string> names = {"var_param", "disturbance_adaptive", "smc"};
  return names;
}

std::vector<WindComparisonFlight> RunWindComparison(
    const std::vector<std::string>& files, int jobs,
    const std::function<void(const std::string&)>& progress) {
  std::vector<WindComparisonFlight> flights;
  for (const std::string& file : files) {
    for (const std::string& controller : WindComparisonControllers()) {
      WindComparisonFlight f;
      f.file = file;
      f.controller = controller;
      // Bad input stops before any flight.
      f.scenario = LoadScenarioWithSets(file, {"controller.type=" + controller});
      flights.push_back(std::move(f));
    }
    if (flights.back().scenario.trajectory.type == TrajectorySpec::Type::kSetPoint) continue;
    for (const std::vector<std::string>& sets : WindComparisonTrackingVariants()) {
      WindComparisonFlight f;
      f.file = file;
      f.controller = "disturbance_adaptive";
      f.sets = sets;
      std::vector<std::string> all = {"controller.type=" + f.controller};
      all.insert(all.end(), sets.begin(), sets.end());
      f.scenario = LoadScenarioWithSets(file, all);
      flights.push_back(std::move(f));
    }
  }
  std::mutex mutex;
  ParallelFor(static_cast<int>(flights.size()), jobs, [&](int i) {
    WindComparisonFlight& f = flights[i];
    f.failure = FlyAndMeasure(f.scenario, &f.result, &f.metrics);
    if (progress) {
      std::lock_guard<std::mutex> lock(mutex);
      progress("wind: " + f.scenario.name + " " + WindComparisonLabel(f) +
               (f.failure.empty() ? " done" : " FAILED"));
    }
  });
  return flights;
}

ReportSection WindComparisonSection(const std::vector<WindComparisonFlight>& flights,
                                    const std::string& directory, bool figures) {
  ReportSection section;
  section.title = kWindComparisonTitle;
  std::ostringstream md;
  md << "The paper's controller has integral action on the vertical axis only (the mass "
        "estimate), so a persistent horizontal force, a mean wind's drag, leaves a steady "
        "offset. The disturbance-adaptive controller (docs/disturbance.md) adds an adaptive "
        "estimate of the external force; the SMC baseline (docs/baseline.md) has a boundary "
        "layer, inside which it is a proportional law. Each scenario file of examples/scenarios/ "
        "is flown by the three controllers with Table 2's schedule (run one with `slung "
        "simulate FILE --set controller.type=C`). Final and steady errors are ‖e_p‖ at the "
        "end and its mean over the last 2 s.\n\n";
  md << "| scenario | controller | final ‖e_p‖ [m] | steady ‖e_p‖, last 2 s [m] | position IAE "
        "[m s] | peak swing [deg] | m̂(T) / m_p [kg] |\n";
  md << "|---|---|---:|---:|---:|---:|---:|\n";
  for (const WindComparisonFlight& f : flights) {
    md << "| `" << f.scenario.name << "` | " << WindComparisonLabel(f) << " | ";
    if (!f.failure.empty()) {
      md << "failed: " << f.failure << " | | | | |\n";
      continue;
    }
    const RunMetrics& m = f.metrics;
    md << Scientific(FinalError(m)) << " | " << Scientific(m.steady_state_position_error) << " | "
       << Format(m.position_iae, 3) << " | " << Format(m.peak_swing * kRadToDeg, 2) << " | "
       << Format(m.final_mass_estimate, 4) << " / " << Format(f.scenario.final_payload_mass(), 3)
       << " |\n";
  }
  md << "\nHow to read it: with a steady wind the var-param controller settles where its "
        "proportional gain balances the drag; the disturbance-adaptive controller's estimate "
        "takes the drag over and the offset decays at the rate of its slow integrator pole. "
        "The price is swing damping: the integrator's phase lag shows in the peak swing. "
        "On the helix the disturbance turns with the vehicle (the circling drag), which a "
        "constant estimate lags; the drag feedforward (`controller.drag_compensation`) takes "
        "the modelled part over, and what remains is the swing loop's push against the lean "
        "the turn needs: the default swing reference (`controller.swing_reference: "
        "acceleration`) leans the desired swing into the turn, the printed zero reference "
        "fights it and ends several times further off (docs/disturbance.md §10). At a set "
        "point the two references are the same law. "
        "`examples/sweeps/wind-direction-speed.yaml` flies the same comparison over the wind's "
        "speed and direction.\n";
  if (figures) {
    if (!IsGnuplotAvailable()) {
      md << "\nFigure skipped: gnuplot (" << GnuplotExecutable() << ") is not available.\n";
    } else {
      std::filesystem::create_directories(std::filesystem::path(directory) / "figures");
      const std::string relative = "figures/wind-comparison.png";
      PngOptions options;
      options.columns = 2;
      options.panel_height = 280;
      options.title = "the controllers in wind";
      try {
        RenderPng(WindComparisonPanels(flights),
                  (std::filesystem::path(directory) / relative).string(), options);
        section.figures.push_back(
            {relative,
             "Position error and swing of each controller in the wind scenarios (one row per "
             "scenario; for the helix a second row zooms on the disturbance-adaptive flights "
             "after the transient)."});
      } catch (const GnuplotError& e) {
        md << "\nFigure skipped: gnuplot failed (" << e.what() << ").\n";
      }
    }
  }
  section.markdown = md.str();
  return section;
}

ReportSection SkippedWindComparisonSection(const std::string& reason) {
  return {kWindComparisonTitle, "Skipped: " + reason + ".\n", {}};
}

}  // namespace slung
