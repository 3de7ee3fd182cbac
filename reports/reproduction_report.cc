#include "reports/reproduction_report.h"

#include <cmath>
#include <filesystem>
#include <utility>

#include "analysis/flight_figures.h"
#include "analysis/gnuplot.h"
#include "analysis/time_series_csv.h"
#include "analysis/time_series_math.h"
#include "common/atomic_file.h"
#include "common/string_format.h"
#include "common/version.h"
#include "config/smc_setup.h"
#include "reports/paper_figures.h"

namespace slung {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
constexpr double kTransient = 5.0;  // s: "converge in 5 s" (paper Sec. IV-A)

// Swing IAE during the first `split` seconds (the transient) and after it.
std::pair<double, double> SplitSwingIae(const TimeSeries& log, const std::string& channel,
                                        double split) {
  const int c = log.ColumnIndex(channel);
  const double t0 = log.time(0), t1 = log.time(log.size() - 1);
  return {IntegrateChannel(log, c, Integrand::kAbs, t0, t0 + split),
          IntegrateChannel(log, c, Integrand::kAbs, t0 + split, t1)};
}

// table3.csv and runs/<case>-<controller>.csv.
void WriteTables(const std::vector<ReproductionCase>& cases, const std::string& directory,
                 ReportFiles* files) {
  namespace fs = std::filesystem;
  const auto path = [&](const std::string& name) { return (fs::path(directory) / name).string(); };
  files->table3 = path("table3.csv");
  WriteFileAtomically(files->table3, FormatTable3Csv(cases));
  std::error_code ec;
  fs::create_directories(path("runs"), ec);
  if (ec) throw FileError(path("runs"), ec.message());
  for (const ReproductionCase& rc : cases) {
    for (const auto* f : {&rc.var_param, &rc.smc}) {
      const std::string file =
          path("runs/" + rc.paper.name + "-" + ControllerTypeName(f->scenario.controller) + ".csv");
      WriteCsv(file, f->result.log);
      files->runs.push_back(file);
    }
  }
}

void AddIntroduction(ReportBuilder* report) {
  report->Paragraph(
      "Paper: *Parameter Adaptive Control for a Quadrotor With a Suspended Unknown Payload "
      "Under External Disturbance*. Its parameter-adaptive controller (**var-param**: eqs. "
      "50–52, 67–69, Table 2 gains, in-flight mass estimate) is compared with its baseline, a "
      "sliding-mode controller with an input shaper on the reference (**SMC**), by the IAE "
      "ratio η = ∫|e_var| dt / ∫|e_smc| dt of eq. (95): η < 1 means the var-param controller "
      "has the smaller error. How to read this report: `docs/report.md`; the SMC and shaper "
      "design: `docs/baseline.md`; every departure from the printed paper: "
      "`docs/paper-errata.md` (paths in the slung source tree).");
}

// The rows of one case's per-flight table: metric, var-param, SMC.
std::vector<std::vector<std::string>> MetricRows(const ReproductionCase& rc) {
  const RunMetrics& a = rc.var_param.metrics;
  const RunMetrics& b = rc.smc.metrics;
  auto row2 = [&](const std::string& name, double va, double vb, const char* fmt) {
    auto cell = [&](double x) { return FormatFinite(fmt, x); };
    return std::vector<std::string>{name, cell(va), cell(vb)};
  };
  std::vector<std::vector<std::string>> rows;
  for (int ch = 0; ch < 5; ++ch) {
    const std::string unit = ch < 3 ? " [m s]" : " [rad s]";
    rows.push_back(row2(std::string("IAE ") + kTable3Channels[ch] + unit,
                        ChannelMetricsOf(a, ch).iae, ChannelMetricsOf(b, ch).iae, "%.4f"));
  }
  rows.push_back(row2("position IAE ∫‖e_p‖ dt [m s]", a.position_iae, b.position_iae, "%.4f"));
  rows.push_back({"settling time [s]",
                  a.settled ? StrFormat("%.2f", a.settling_time) : "not settled",
                  b.settled ? StrFormat("%.2f", b.settling_time) : "not settled"});
  rows.push_back(row2("overshoot [%]", a.overshoot_percent, b.overshoot_percent, "%.1f"));
  rows.push_back(row2("steady-state ‖e_p‖ [m]", a.steady_state_position_error,
                      b.steady_state_position_error, "%.2e"));
  for (const std::string ch : {"alpha", "beta"}) {
    const auto sa = SplitSwingIae(rc.var_param.result.log, ch, kTransient);
    const auto sb = SplitSwingIae(rc.smc.result.log, ch, kTransient);
    rows.push_back(row2("IAE " + ch + ", first 5 s [rad s]", sa.first, sb.first, "%.4f"));
    rows.push_back(row2("IAE " + ch + ", after 5 s [rad s]", sa.second, sb.second, "%.4f"));
  }
  rows.push_back(
      row2("peak swing [deg]", a.peak_swing * kRadToDeg, b.peak_swing * kRadToDeg, "%.2f"));
  rows.push_back(row2("residual swing, last 2 s [deg]", a.residual_swing * kRadToDeg,
                      b.residual_swing * kRadToDeg, "%.3f"));
  rows.push_back(row2("peak tilt [deg]", rc.var_param.peak_tilt * kRadToDeg,
                      rc.smc.peak_tilt * kRadToDeg, "%.2f"));
  rows.push_back(row2("thrust effort ∫f² dt [N² s]", a.thrust_effort, b.thrust_effort, "%.1f"));
  rows.push_back(
      row2("torque effort ∫‖τ‖² dt [N² m² s]", a.torque_effort, b.torque_effort, "%.2e"));
  rows.push_back(row2("thrust chattering, last 2 s [N/s]", a.steady_thrust_variation_rate,
                      b.steady_thrust_variation_rate, "%.2e"));
  rows.push_back(
      row2("final mass estimate [kg]", a.final_mass_estimate, b.final_mass_estimate, "%.4f"));
  rows.push_back({"solver steps", std::to_string(rc.var_param.result.statistics.steps),
                  std::to_string(rc.smc.result.statistics.steps)});
  return rows;
}

void AddPerFlightMetricsSection(const std::vector<ReproductionCase>& cases, ReportBuilder* report) {
  report->Heading(2, "Per-flight metrics");
  report->Paragraph(
      "Errors are e_p = p_q − p_d against the unshaped desired trajectory p_d (the task), and "
      "the swing angles α, β against 0. Definitions: `docs/analysis.md`. Settling: 2 % of the "
      "peak position-error norm; steady state: the last 2 s.");
  for (const ReproductionCase& rc : cases) {
    report->Heading(3, rc.paper.title);
    report->Table({"metric", "var-param", "SMC"}, MetricRows(rc));
  }
}

std::string VehicleParagraph(const Scenario& smc) {
  return "Both controllers fly the same vehicle (m_q = " +
         StrFormat("%g", smc.vehicle.quadrotor_mass) +
         " kg, L = " + StrFormat("%g", smc.vehicle.cable_length) +
         " m, J = diag(11.9, 11.9, 20.8)·10⁻³ kg m²), drag (eq. 94 as linear + quadratic drag, "
         "μ1 = " +
         StrFormat("%g", smc.drag_mu1) + ", μ2 = " + StrFormat("%g", smc.drag_mu2) +
         "), attitude controller (eq. 21, ω_n = " +
         StrFormat("%g", smc.attitude_natural_frequency) +
         " rad/s, ζ = " + StrFormat("%g", smc.attitude_damping_ratio) +
         ") and mass estimator (eq. 69 sign-corrected, k_m from Table 2, m̂(0) = " +
         StrFormat("%g", smc.initial_mass_estimate) + " kg), for " + StrFormat("%g", smc.duration) +
         " s from rest with the payload hanging straight down.";
}

std::string SmcBullet(const Scenario& smc) {
  const SlidingModeDesign d = ResolveSmcDesign(smc);
  const SlidingModeGains g = ResolveSmcGains(smc);
  return "**SMC** (`docs/baseline.md`): sliding surfaces s = ė + λe + c₁θ̇ + c₀θ per horizontal "
         "axis (θ = (β, −α)) and s_z = ė_z + λ_z e_z, reaching law ṡ = −K sat(s/φ), equivalent "
         "control from the var-param model with m̂. Gains chosen so that the SMC's linearised "
         "closed loop at hover equals the var-param's at m_p = " +
         StrFormat("%g", smc.smc.design_mass) + " kg (the middle of the payload range): " +
         "sliding pole ω_p = " + StrFormat("%.4f", d.position_bandwidth) +
         " rad/s, swing mode ω_s = " + StrFormat("%.4f", d.swing_frequency) +
         " rad/s with ζ_s = " + StrFormat("%.4f", d.swing_damping) +
         ", reaching rate κ_h = " + StrFormat("%.4f", d.horizontal_reaching_rate) +
         " 1/s; λ_z = " + StrFormat("%.4f", d.vertical_bandwidth) +
         ", κ_z = " + StrFormat("%.4f", d.vertical_reaching_rate) +
         " 1/s. Surface: λ = " + StrFormat("%.4f", g.lambda_horizontal) +
         " 1/s, c₁ = " + StrFormat("%.4f", g.swing_rate) +
         " m, c₀ = " + StrFormat("%.4f", g.swing_angle) + " m/s. Switching gains K = (" +
         StrFormat("%g", g.switching_gain.x()) + ", " + StrFormat("%g", g.switching_gain.y()) +
         ", " + StrFormat("%g", g.switching_gain.z()) + ") m/s², boundary layers φ = (" +
         StrFormat("%.4f", g.boundary_layer.x()) + ", " + StrFormat("%.4f", g.boundary_layer.y()) +
         ", " + StrFormat("%.4f", g.boundary_layer.z()) + ") m/s.";
}

std::string ShaperBullet(const Scenario& smc) {
  const ResolvedShaper shaper = ResolveSmcShaper(smc);
  double delay = 0.0;
  for (size_t i = 0; i < shaper.impulses.times.size(); ++i) {
    delay += shaper.impulses.amplitudes[i] * shaper.impulses.times[i];
  }
  std::string amplitudes, times;
  for (size_t i = 0; i < shaper.impulses.times.size(); ++i) {
    // Appended piecewise: GCC 12 misreports const char* + std::string&& here (-Wrestrict).
    amplitudes += i ? ", " : "";
    amplitudes += StrFormat("%.4f", shaper.impulses.amplitudes[i]);
    times += i ? ", " : "";
    times += StrFormat("%.4f", shaper.impulses.times[i]);
  }
  return "**Input shaper** (SMC only): " + shaper.type +
         " on the SMC's closed-loop swing mode (ω = " + StrFormat("%.4f", shaper.frequency) +
         " rad/s, ζ = " + StrFormat("%.4f", shaper.damping) + "), amplitudes A = (" + amplitudes +
         "), times t = (" + times + ") s, mean delay Σ A_i t_i = " + StrFormat("%.3f", delay) +
         " s; it shapes p_d, ṗ_d and p̈_d alike (history sampled every " +
         StrFormat("%.5f", shaper.sample_period) + " s).";
}

void AddParametersSection(const std::vector<ReproductionCase>& cases, ReportBuilder* report) {
  report->Heading(2, "Parameters");
  if (cases.empty()) return;
  const Scenario& smc = cases[0].smc.scenario;
  report->Paragraph(VehicleParagraph(smc));
  report->Bullets({
      "**var-param**: Table 2 gains evaluated at the current estimate m̂.",
      SmcBullet(smc),
      ShaperBullet(smc),
      "Integrator: " + cases[0].smc.result.integrator + "; log every " +
          StrFormat("%g", smc.log_period) + " s.",
  });
  report->Paragraph(
      "Departures from the printed paper (details and the tests that show each: "
      "`docs/paper-errata.md`): the swing-model misprints of eqs. (3), (12)–(13), (40), (42) "
      "are corrected; eq. (51) uses the estimate m̂; the estimator sign of eq. (69) is "
      "corrected (the printed one is unstable); eq. (19) compares rates in one frame; "
      "eq. (94) is used as linear + quadratic drag in speed; the SMC law of Sec. IV is garbled "
      "and replaced by the law above; values the paper does not give (attitude gains, SMC and "
      "shaper parameters, m̂(0) = 0, the 20 s horizon, zero initial swing) are chosen as stated "
      "in `docs/scenarios.md` and `docs/baseline.md`.");
  report->Paragraph("The resolved scenario of every flight (every parameter actually used):");
  for (const ReproductionCase& rc : cases) {
    for (const auto* f : {&rc.var_param, &rc.smc}) {
      report->Code(rc.paper.name + " " + ControllerTypeName(f->scenario.controller),
                   ScenarioToJson(f->scenario).dump(2));
    }
  }
}

}  // namespace

ReportFiles WriteReproductionReport(const std::vector<ReproductionCase>& cases,
                                    const std::string& directory, const ReportOptions& options) {
  ReportFiles files;
  WriteTables(cases, directory, &files);
  const std::vector<PaperFigure> figures = MakePaperFigures(cases);
  const RenderedFigures rendered =
      RenderPaperFigures(figures, directory, options.figures, options.jobs, options.progress);
  files.figures = rendered.files;
  files.figures_skipped = rendered.skipped;
  files.figures_note = rendered.note;

  ReportBuilder report("slung: reproduction of Table 3 and Figs. 3–6");
  AddIntroduction(&report);
  AddTable3Sections(cases, &report);
  AddPerFlightMetricsSection(cases, &report);
  AddPaperFiguresSection(cases, figures, rendered, &report);
  if (!rendered.skipped) {
    // Linked, not embedded: a few hundred kB each would swell report.html.
    std::string links;
    try {
      for (const ReproductionCase& rc : cases) {
        const std::string file = "figures/" + rc.paper.name + "-animation.gif";
        const std::string path = (std::filesystem::path(directory) / file).string();
        WriteFlightAnimation(rc.var_param.result.log, rc.paper.title + " (var-param)", path);
        files.animations.push_back(path);
        links += std::string(links.empty() ? "" : ", ") + "[" + rc.paper.name + "](" + file + ")";
      }
      report.Paragraph(
          "Animations of the var-param flights (vehicle, cable and payload, 5× real time; GIF "
          "files beside the report): " +
          links + ".");
    } catch (const GnuplotError& e) {
      report.Paragraph(std::string("**Animations skipped:** ") + e.what());
    }
  }
  for (const ReportSection& section : options.sections) report.Section(section, directory);
  AddParametersSection(cases, &report);
  report.Paragraph(
      "Files: `table3.csv`, `runs/<case>-<controller>.csv` (trajectory.csv columns), " +
      std::string(files.figures_skipped ? "" : "`figures/*.png`, ") +
      "`report.md` (figures beside it) and `report.html` (figures embedded).");
  report.Paragraph("Written by " + SlungVersionLine() + ".");

  namespace fs = std::filesystem;
  files.markdown = (fs::path(directory) / "report.md").string();
  files.html = (fs::path(directory) / "report.html").string();
  WriteFileAtomically(files.markdown, report.markdown());
  WriteFileAtomically(files.html, report.html());
  return files;
}

}  // namespace slung
