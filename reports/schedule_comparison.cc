#include "reports/schedule_comparison.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "analysis/gnuplot.h"
#include "common/string_format.h"
#include "design/gain_schedule_design.h"
#include "stability/closed_loop_matrix.h"
#include "stability/eigenvalue_tracking.h"

namespace slung {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const char* const kChannelNames[5] = {"x", "y", "z", "α", "β"};

// A table cell: "n/a" for a non-finite value, and 0, not -0, for one that rounds to zero.
std::string Cell(const char* format, double x) {
  std::string out = FormatFinite(format, x);
  if (out[0] == '-' && out.find_first_of("123456789") == std::string::npos) out.erase(0, 1);
  return out;
}

// gnuplot.h has no axis ranges: two invisible one-point series widen the autoscaled y range so
// that no curve runs along the frame and the legend (top right) sits over empty space.
void Pad(Figure* f) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo, x0 = 0.0;
  int entries = 0;
  for (const PlotSeries& p : f->series) {
    entries += p.label.empty() ? 0 : 1;
    for (double y : p.y) {
      if (!std::isfinite(y)) continue;
      lo = std::min(lo, y);
      hi = std::max(hi, y);
    }
    if (!p.x.empty()) x0 = p.x.front();
  }
  if (!std::isfinite(lo)) return;
  const double range = hi > lo ? hi - lo : std::max(1e-3, std::abs(hi));
  f->series.push_back({"", {x0}, {hi + (0.15 * entries + 0.1) * range}});
  f->series.push_back({"", {x0}, {lo - 0.05 * range}});
}

std::vector<Figure> Padded(std::vector<Figure> panels) {
  for (Figure& f : panels) Pad(&f);
  return panels;
}

ScheduleStability Certify(const GainSchedule& schedule, const std::vector<double>& masses,
                          const CertificateOptions& options) {
  ScheduleStability s;
  s.certificate = CertifyGainSchedule(schedule, masses, options);
  s.max_abscissa = -std::numeric_limits<double>::infinity();
  s.max_abscissa_where_passing = -std::numeric_limits<double>::infinity();
  bool any_pass = false;
  for (const MassCertificate& m : s.certificate.masses) {
    if (m.spectral_abscissa > s.max_abscissa) {
      s.max_abscissa = m.spectral_abscissa;
      s.worst_mass = m.payload_mass;
    }
    if (m.pass) {
      any_pass = true;
      s.max_abscissa_where_passing = std::max(s.max_abscissa_where_passing, m.spectral_abscissa);
    } else {
      s.failed_masses.push_back(m.payload_mass);
    }
  }
  if (!any_pass) s.max_abscissa_where_passing = kNaN;
  return s;
}

// The eigenvalue of `eigenvalues` with the largest real part and, among conjugates, the
// non-negative imaginary part.
std::complex<double> Slowest(const Eigen::VectorXcd& eigenvalues) {
  std::complex<double> best = eigenvalues[0];
  for (int i = 0; i < eigenvalues.size(); ++i) {
    const std::complex<double> l = eigenvalues[i];
    if (l.real() > best.real() + 1e-12 ||
        (std::abs(l.real() - best.real()) <= 1e-12 && l.imag() > best.imag())) {
      best = l;
    }
  }
  return best;
}

std::string Complex(std::complex<double> l) {
  const double re = std::abs(l.real()) < 5e-13 ? 0.0 : l.real();
  if (std::abs(l.imag()) < 5e-13) return Cell("%.4g", re);
  return Cell("%.4g", re) + " ± " + Cell("%.4g", std::abs(l.imag())) + "i";
}

// Verdict sentences for one schedule (plain statements, computed from the certificate).
std::string StabilityText(const std::string& who, const ScheduleStability& s,
                          const std::vector<double>& masses, double margin) {
  const size_t n = masses.size();
  const std::string range = Cell("%g", masses.front()) + "–" + Cell("%g", masses.back()) + " kg";
  std::string text;
  if (s.failed_masses.empty()) {
    text = "**" + who + ": certified** at all " + std::to_string(n) + " masses of " + range +
           "; margin −max Re λ(A2) = " + Cell("%.4f", -s.max_abscissa) +
           " 1/s (smallest at m_p = " + Cell("%g", s.worst_mass) + " kg)";
    if (margin > 0.0) text += ", required σ = " + Cell("%g", margin) + " 1/s";
    return text + ".";
  }
  text = "**" + who + ": NOT certified** over " + range + ": it fails at " +
         std::to_string(s.failed_masses.size()) + " of " + std::to_string(n) + " masses (m_p = ";
  for (size_t i = 0; i < s.failed_masses.size() && i < 5; ++i) {
    text += (i ? ", " : "") + Cell("%g", s.failed_masses[i]);
  }
  text += s.failed_masses.size() > 5 ? ", … kg)." : " kg).";
  // Explain the first failure from its certificate.
  for (const MassCertificate& m : s.certificate.masses) {
    if (m.pass) continue;
    const std::complex<double> slowest = Slowest(m.eigenvalues);
    text += " At m_p = " + Cell("%g", m.payload_mass) + " kg the slowest eigenvalues of A2 are " +
            Complex(slowest) + " 1/s";
    const bool no_swing_gains = m.gains.kpl.isZero(0.0) && m.gains.kdl.isZero(0.0);
    if (no_swing_gains && std::abs(slowest.real()) < 1e-9) {
      text +=
          ": the swing gains K_pL and K_dL are zero there, so the pendulum mode is undamped "
          "(λ = ±i√(g/L)) and no certificate that includes this mass is possible, whatever "
          "the margin";
    } else {
      std::string failing;
      for (const StabilityCondition& c : m.conditions) {
        if (!c.pass)
          failing += (failing.empty() ? "" : ", ") + c.name + " = " + Cell("%.3g", c.value);
      }
      if (!failing.empty()) text += "; failing Routh–Hurwitz conditions: " + failing;
    }
    text += ".";
    break;
  }
  if (std::isfinite(s.max_abscissa_where_passing)) {
    text +=
        " Where it passes, its margin is " + Cell("%.4f", -s.max_abscissa_where_passing) + " 1/s.";
  }
  return text;
}

std::string CaseRow(const ScheduleCaseIae& c, bool designed) {
  const Eigen::Matrix<double, 5, 1>& iae = designed ? c.designed_iae : c.reference_iae;
  std::string row = "| " + c.name + " | " + (designed ? "designed" : "Table 2") + " |";
  if (designed && c.designed_failed) {
    return row + " failed: " + c.designed_failure + " | | | | | | |";
  }
  for (int k = 0; k < 5; ++k) row.append(" ").append(Cell("%.4f", iae[k])).append(" |");
  row.append(" ").append(Cell("%.4f", iae.sum())).append(" | ");
  row.append(Cell("%.2f", designed ? c.designed_max_thrust : c.reference_max_thrust)).append(" |");
  return row;
}

// ---------------------------------------------------------------------------------------------
// Figures.

const GainSchedule& Pick(const ScheduleComparison& c, int s) {
  return s == 0 ? *c.reference : *c.designed;
}
std::string Who(int s) { return s == 0 ? "Table 2" : "designed"; }

std::vector<Figure> GainFigures(const ScheduleComparison& c) {
  const char* names[6] = {"K_pq,x [1/s^2]", "K_pq,z [1/s^2]",    "K_dq,x [1/s]",
                          "K_dq,z [1/s]",   "K_pL,beta [1/s^2]", "K_dL,beta [1/s]"};
  std::vector<Figure> panels(6);
  for (int k = 0; k < 6; ++k) {
    panels[k].title = names[k];
    panels[k].xlabel = "payload mass [kg]";
    panels[k].ylabel = names[k];
    for (int s = 0; s < 2; ++s) {
      PlotSeries series{Who(s), {}, {}};
      for (double m : c.masses) {
        const PositionGains g = Pick(c, s).Evaluate(m);
        const double v[6] = {g.kpq.x(), g.kpq.z(), g.kdq.x(), g.kdq.z(), g.kpl.y(), g.kdl.y()};
        series.x.push_back(m);
        series.y.push_back(v[k]);
      }
      panels[k].series.push_back(series);
    }
  }
  return panels;
}

// Re λ and |Im λ| of the x–β and z blocks (and y–α where it differs from x–β) over mass, one
// curve per eigenvalue index.
std::vector<Figure> PoleFigures(const ScheduleComparison& c, bool* y_alpha_differs) {
  *y_alpha_differs = false;
  for (int s = 0; s < 2; ++s) {
    for (double m : c.masses) {
      const PositionGains g = Pick(c, s).Evaluate(m);
      *y_alpha_differs = *y_alpha_differs ||
                         XBetaGains(g).kp_position != YAlphaGains(g).kp_position ||
                         XBetaGains(g).kd_position != YAlphaGains(g).kd_position ||
                         XBetaGains(g).kp_swing != YAlphaGains(g).kp_swing ||
                         XBetaGains(g).kd_swing != YAlphaGains(g).kd_swing;
    }
  }
  std::vector<Figure> panels(4);
  for (int s = 0; s < 2; ++s) {
    Figure& re = panels[s];
    Figure& im = panels[2 + s];
    re = {Who(s) + ": Re(lambda) of A2", "payload mass [kg]", "Re(lambda) [1/s]", {}};
    im = {Who(s) + ": |Im(lambda)| of A2", "payload mass [kg]", "|Im(lambda)| [1/s]", {}};
    std::vector<std::string> labels;
    for (int i = 0; i < 4; ++i) labels.push_back(std::string("x-beta ") += std::to_string(i + 1));
    if (*y_alpha_differs) {
      for (int i = 0; i < 4; ++i)
        labels.push_back(std::string("y-alpha ") += std::to_string(i + 1));
    }
    for (int i = 0; i < 2; ++i) labels.push_back(std::string("z ") += std::to_string(i + 1));
    for (const std::string& label : labels) {
      re.series.push_back({label, {}, {}});
      im.series.push_back({label, {}, {}});
    }
    // Each block's eigenvalues followed over mass (a sort would swap curves where they cross).
    std::vector<Eigen::VectorXcd> xb, ya, z;
    for (double m : c.masses) {
      const PositionGains g = Pick(c, s).Evaluate(m);
      xb.push_back(XBetaBlock(g, c.cable_length, c.gravity).eigenvalues());
      if (*y_alpha_differs) ya.push_back(YAlphaBlock(g, c.cable_length, c.gravity).eigenvalues());
      z.push_back(VerticalBlock(g).eigenvalues());
    }
    xb = TrackEigenvalues(std::move(xb));
    ya = TrackEigenvalues(std::move(ya));
    z = TrackEigenvalues(std::move(z));
    for (size_t k = 0; k < c.masses.size(); ++k) {
      std::vector<std::complex<double>> all(xb[k].data(), xb[k].data() + 4);
      if (*y_alpha_differs) all.insert(all.end(), ya[k].data(), ya[k].data() + 4);
      all.insert(all.end(), z[k].data(), z[k].data() + 2);
      for (size_t i = 0; i < all.size(); ++i) {
        re.series[i].x.push_back(c.masses[k]);
        re.series[i].y.push_back(all[i].real());
        im.series[i].x.push_back(c.masses[k]);
        im.series[i].y.push_back(std::abs(all[i].imag()));
      }
    }
  }
  return panels;
}

Figure AbscissaFigure(const ScheduleComparison& c) {
  Figure f{"Spectral abscissa of A2 (stable below the line)",
           "payload mass [kg]",
           "max Re(lambda) [1/s]",
           {}};
  for (int s = 0; s < 2; ++s) {
    const ScheduleStability& st = s == 0 ? c.reference_stability : c.designed_stability;
    PlotSeries series{Who(s), {}, {}};
    for (const MassCertificate& m : st.certificate.masses) {
      series.x.push_back(m.payload_mass);
      series.y.push_back(m.spectral_abscissa);
    }
    f.series.push_back(series);
  }
  f.series.push_back({c.options.margin > 0.0 ? "-sigma (required)" : "stability boundary", c.masses,
                      std::vector<double>(c.masses.size(), -c.options.margin)});
  return f;
}

}  // namespace

ScheduleComparison CompareSchedules(const std::vector<ReproductionCase>& flown,
                                    std::shared_ptr<const GainSchedule> designed,
                                    const std::string& designed_name,
                                    const ScheduleComparisonOptions& options) {
  if (flown.empty()) throw std::invalid_argument("CompareSchedules: no cases");
  if (!designed) throw std::invalid_argument("CompareSchedules: no designed schedule");
  if (!(options.mass_min >= 0.0) || !(options.mass_max >= options.mass_min) ||
      !(options.mass_step > 0.0) || !std::isfinite(options.mass_max)) {
    throw std::invalid_argument("CompareSchedules: bad mass grid");
  }
  ScheduleComparison c;
  c.designed_name = designed_name;
  c.designed = std::move(designed);
  const Scenario& first = flown.front().var_param.scenario;
  c.reference = first.gain_schedule;
  if (!c.reference) throw std::invalid_argument("CompareSchedules: flights without a schedule");
  c.cable_length = first.vehicle.cable_length;
  c.gravity = first.vehicle.gravity;
  c.options = options;
  c.masses =
      ParseMassRange(Cell("%.17g", options.mass_min) + ":" + Cell("%.17g", options.mass_max) + ":" +
                     Cell("%.17g", options.mass_step));
  CertificateOptions certificate;
  certificate.cable_length = c.cable_length;
  certificate.gravity = c.gravity;
  certificate.margin = options.margin;
  certificate.quadrotor_mass = first.vehicle.quadrotor_mass;
  c.reference_stability = Certify(*c.reference, c.masses, certificate);
  c.designed_stability = Certify(*c.designed, c.masses, certificate);

  std::vector<Scenario> scenarios;
  for (const ReproductionCase& rc : flown) scenarios.push_back(rc.var_param.scenario);
  const std::vector<FlightCaseResult> designed_flights =
      FlyCases(*c.designed, scenarios, {}, first.log_period, options.jobs);
  bool failed = false;
  for (size_t i = 0; i < flown.size(); ++i) {
    const ReproductionCase& rc = flown[i];
    ScheduleCaseIae row;
    row.name = rc.paper.name;
    row.title = rc.paper.title;
    row.payload_mass = rc.paper.payload_mass;
    const RunMetrics& m = rc.var_param.metrics;
    row.reference_iae << m.x.iae, m.y.iae, m.z.iae, m.alpha.iae, m.beta.iae;
    row.reference_max_thrust = rc.var_param.result.log.Column("thrust").maxCoeff();
    row.designed_iae = designed_flights[i].iae;
    row.designed_max_thrust = designed_flights[i].max_thrust;
    row.designed_failed = designed_flights[i].failed;
    row.designed_failure = designed_flights[i].failure;
    failed = failed || row.designed_failed;
    c.reference_total_iae += row.reference_iae.sum();
    c.designed_total_iae += row.designed_iae.sum();
    c.cases.push_back(row);
  }
  if (failed) c.designed_total_iae = kNaN;
  c.iae_reduction = 1.0 - c.designed_total_iae / c.reference_total_iae;
  return c;
}

namespace {

// The introduction and "### Result": summed IAE and both stability verdicts.
void WriteResult(const ScheduleComparison& c, std::ostringstream& md) {
  md << "The var-param controller flown with the schedule `" << c.designed_name << "` ("
     << c.designed->description() << ") instead of " << c.reference->description()
     << ", on the same " << c.cases.size() << (c.cases.size() == 1 ? " case" : " cases")
     << " as above, and both schedules' linear closed loop A2 (eq. 70) certified over payload "
        "mass as `slung verify` does. How it was designed: `docs/design.md`; why Table 2 cannot "
        "be certified at 0 kg: `docs/stability.md` §7 and §10.\n\n";

  md << "### Result\n\n";
  const double reduction = 100.0 * c.iae_reduction;
  md << "- **Summed IAE of the " << c.cases.size() << " cases** (x, y, z in m s plus α, β in "
     << "rad s): Table 2 " << Cell("%.4f", c.reference_total_iae) << ", designed "
     << Cell("%.4f", c.designed_total_iae) << ": **"
     << (std::isfinite(reduction)
             ? Cell("%.1f", std::abs(reduction)) + (reduction >= 0.0 ? " % lower" : " % higher")
             : std::string("not comparable: a designed flight failed"))
     << "** with the designed schedule (the design target is at least 40 % lower).\n";
  md << "- " << StabilityText("Designed", c.designed_stability, c.masses, c.options.margin) << "\n";
  md << "- " << StabilityText("Table 2", c.reference_stability, c.masses, c.options.margin)
     << "\n\n";
}

// "### IAE of the paper's cases": both schedules per case, then per channel.
void WriteIaeTable(const ScheduleComparison& c, std::ostringstream& md) {
  md << "### IAE of the paper's cases (var-param controller)\n\n";
  md << "| case | schedule | IAE x [m s] | IAE y [m s] | IAE z [m s] | IAE α [rad s] | "
        "IAE β [rad s] | sum | max thrust [N] |\n"
        "|---|---|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const ScheduleCaseIae& row : c.cases) {
    md << CaseRow(row, false) << "\n" << CaseRow(row, true) << "\n";
  }
  md << "\nPer channel, designed against Table 2 (summed over the cases): ";
  for (int k = 0; k < 5; ++k) {
    double a = 0.0, b = 0.0;
    for (const ScheduleCaseIae& row : c.cases) {
      a += row.reference_iae[k];
      b += row.designed_failed ? kNaN : row.designed_iae[k];
    }
    md << (k ? ", " : "") << kChannelNames[k] << " " << Cell("%.4f", a) << " → " << Cell("%.4f", b);
  }
  md << ". Both flights of a case are the same scenario except for the gain schedule: the Table "
        "2 numbers are the var-param flights of the tables above.\n\n";
}

// "### Stability margin over payload mass": max Re λ(A2) and pass/fail every 0.1 kg.
void WriteMarginTable(const ScheduleComparison& c, std::ostringstream& md) {
  md << "### Stability margin over payload mass\n\n";
  md << "max Re λ(A2) at every " << Cell("%g", std::max(0.1, c.options.mass_step))
     << " kg (the certificate uses every " << Cell("%g", c.options.mass_step)
     << " kg); pass: all 14 Routh–Hurwitz conditions > 0 and max Re λ ≤ −σ with σ = "
     << Cell("%g", c.options.margin) << " 1/s.\n\n";
  md << "| m_p [kg] | Table 2 max Re λ [1/s] | Table 2 | designed max Re λ [1/s] | designed |\n"
        "|---:|---:|---|---:|---|\n";
  const double shown = std::max(0.1, c.options.mass_step);
  for (size_t i = 0; i < c.masses.size(); ++i) {
    const double m = c.masses[i];
    const double k = (m - c.masses.front()) / shown;
    if (std::abs(k - std::round(k)) > 1e-6 && i + 1 != c.masses.size()) continue;
    const MassCertificate& a = c.reference_stability.certificate.masses[i];
    const MassCertificate& b = c.designed_stability.certificate.masses[i];
    md << "| " << Cell("%g", m) << " | " << Cell("%.4f", a.spectral_abscissa) << " | "
       << (a.pass ? "pass" : "**FAIL**") << " | " << Cell("%.4f", b.spectral_abscissa) << " | "
       << (b.pass ? "pass" : "**FAIL**") << " |\n";
  }
  md << "\n";
}

// The three PNGs under DIRECTORY/figures/ (or why there are none), listed in section->figures.
void WriteFigures(const ScheduleComparison& c, const std::string& report_directory, bool figures,
                  std::ostringstream& md, ReportSection* section) {
  namespace fs = std::filesystem;
  if (!figures) {
    md << "Figures (gains, pole migration, spectral abscissa over mass) were not requested.\n";
  } else if (!IsGnuplotAvailable()) {
    md << "**Figures skipped:** gnuplot ('" << GnuplotExecutable()
       << "') could not be run; the tables above do not depend on it.\n";
  } else {
    const fs::path dir = fs::path(report_directory) / "figures";
    std::error_code ec;
    fs::create_directories(dir, ec);
    bool y_alpha_differs = false;
    const std::vector<Figure> poles = PoleFigures(c, &y_alpha_differs);
    try {
      PngOptions grid;
      grid.columns = 2;
      grid.title = "Gains vs payload mass: Table 2 and designed";
      RenderPng(Padded(GainFigures(c)), (dir / "design-gains.png").string(), grid);
      PngOptions two;
      two.columns = 2;
      two.title = "Pole migration of A2 over payload mass";
      RenderPng(Padded(poles), (dir / "design-poles.png").string(), two);
      PngOptions one;
      one.panel_height = 380;
      RenderPng(Padded({AbscissaFigure(c)}), (dir / "design-abscissa.png").string(), one);
      section->figures = {
          {"figures/design-gains.png",
           "Gains of both schedules over payload mass (the schedule is evaluated at the mass "
           "estimate m̂; x and y gains " +
               std::string(y_alpha_differs ? "differ" : "are equal") + ")."},
          {"figures/design-poles.png",
           "Pole migration: real and imaginary parts of the eigenvalues of A2 over payload mass, "
           "per block (x–β" +
               std::string(y_alpha_differs ? ", y–α" : "; y–α has the same spectrum") + "; z)." +
               (c.reference_stability.certificate.masses.front().spectral_abscissa > -1e-9
                    ? " Table 2's slowest x–β pair starts on the imaginary axis at " +
                          Cell("%g", c.masses.front()) + " kg."
                    : std::string())},
          {"figures/design-abscissa.png",
           "Spectral abscissa max Re λ(A2) over payload mass: below the line is stable; the "
           "distance to it is the margin."}};
    } catch (const GnuplotError& e) {
      section->figures.clear();
      md << "**Figures skipped:** gnuplot failed: " << e.what() << "\n";
    }
  }
}

}  // namespace

ReportSection ScheduleComparisonSection(const ScheduleComparison& c,
                                        const std::string& report_directory, bool figures) {
  ReportSection section;
  section.title = kScheduleComparisonTitle;
  std::ostringstream md;
  WriteResult(c, md);
  WriteIaeTable(c, md);
  WriteMarginTable(c, md);
  WriteFigures(c, report_directory, figures, md, &section);
  section.markdown = md.str();
  return section;
}

ReportSection SkippedScheduleComparisonSection(const std::string& reason) {
  ReportSection section;
  section.title = kScheduleComparisonTitle;
  section.markdown = "**Skipped:** " + reason +
                     ". Run `slung reproduce --designed-schedule FILE` with a schedule written "
                     "by `slung design` (the shipped one is `examples/schedules/designed.yaml` "
                     "in the slung source tree; `docs/design.md`).";
  return section;
}

}  // namespace slung
