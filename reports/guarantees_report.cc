#include "reports/guarantees_report.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "analysis/gnuplot.h"
#include "common/string_format.h"

namespace slung {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The grid lo, lo + step, …, hi (hi included within rounding).
std::vector<double> Grid(double lo, double hi, double step) {
  std::vector<double> masses;
  const int n = static_cast<int>(std::floor((hi - lo) / step + 1e-9));
  for (int i = 0; i <= n; ++i) masses.push_back(lo + i * step);
  return masses;
}

ScheduleGuarantees Certify(const std::string& name, std::shared_ptr<const GainSchedule> schedule,
                           const FullLoopParameters& nominal, const GuaranteesOptions& o) {
  ScheduleGuarantees g;
  g.name = name;
  g.schedule = schedule;
  CertificateOptions grid;
  grid.cable_length = nominal.cable_length;
  grid.gravity = nominal.gravity;
  grid.margin = o.margin;
  grid.quadrotor_mass = nominal.quadrotor_mass;
  g.grid = CertifyGainSchedule(*schedule, Grid(o.mass_min, o.mass_max, o.grid_step), grid);
  ContinuumOptions c;
  c.cable_length = nominal.cable_length;
  c.gravity = nominal.gravity;
  c.margin = o.margin;
  c.mass_min = o.mass_min;
  c.mass_max = o.mass_max;
  g.continuum = CertifyContinuum(*schedule, c);
  c.mass_min = o.inner_min;
  g.continuum_inner = CertifyContinuum(*schedule, c);
  g.moving = CertifyMovingEstimate(*schedule, o.mass_min, o.mass_max, o.margin,
                                   nominal.cable_length, nominal.gravity);
  g.moving_inner = CertifyMovingEstimate(*schedule, o.inner_min, o.mass_max, o.margin,
                                         nominal.cable_length, nominal.gravity);
  const std::vector<double> inner = Grid(o.inner_min, o.mass_max, o.grid_step);
  g.uncertainty = ModelUncertainty(*schedule, inner, nominal, o.margin);
  g.disk_margins = DiskMargins(*schedule, inner, nominal.cable_length, nominal.gravity);
  return g;
}

// ---- the table's cells ----

std::string GridCell(const StabilityCertificate& cert) {
  std::vector<double> failed;
  double worst = -std::numeric_limits<double>::infinity();
  for (const MassCertificate& m : cert.masses) {
    if (!m.pass) {
      failed.push_back(m.payload_mass);
    } else {
      worst = std::max(worst, m.spectral_abscissa);
    }
  }
  const std::string n = std::to_string(cert.masses.size());
  if (failed.empty()) {
    return "**yes**: all " + n + " masses; margin " + FormatFinite("%.3f", -worst) + " 1/s";
  }
  return "**no**: fails at " + std::to_string(failed.size()) + " of " + n + " (first " +
         StrFormat("%g", failed.front()) + " kg)" +
         (failed.size() < cert.masses.size()
              ? "; the others have margin " + FormatFinite("%.3f", -worst) + " 1/s"
              : std::string());
}

// A condition's name for a Markdown cell: "·" for "*", which the renderer takes for emphasis.
std::string ConditionName(const ContinuumCondition& c) {
  std::string name;
  for (char ch : c.name) name += ch == '*' ? std::string("·") : std::string(1, ch);
  return name;
}

std::string ContinuumCell(const ContinuumCertificate& cert) {
  if (cert.pass) {
    const ContinuumCondition* lowest = &cert.conditions.front();
    for (const ContinuumCondition& c : cert.conditions) {
      if (c.minimum.lo < lowest->minimum.lo) lowest = &c;
    }
    return "**yes**: all 14 conditions proven > 0; the smallest, " + ConditionName(*lowest) +
           ", is " + StrFormat("%.4g", lowest->minimum.lo) + " at " +
           StrFormat("%.3f", lowest->argmin_mass) + " kg";
  }
  for (const ContinuumCondition& c : cert.conditions) {
    if (c.pass || c.failing_bands.empty()) continue;
    const MassBand& b = c.failing_bands.front();
    return "**no**: " + ConditionName(c) + (b.proven ? " is ≤ 0" : " is not proven > 0") + " on [" +
           StrFormat("%.6g", b.lo) + ", " + StrFormat("%.6g", b.hi) + "] kg";
  }
  return "**no**";
}

std::string MovingCell(const MovingEstimateCertificate& m) {
  if (m.common_pass) {
    double condition = 0.0;
    for (const ParameterLyapunovResult& r : m.common) condition = std::max(condition, r.condition);
    return "**yes**, at any rate: a common P (condition number ≤ " + StrFormat("%.3g", condition) +
           ")";
  }
  if (m.certified_rate > 0.0) {
    // No "|" here: it would split the Markdown table's cell.
    return "**yes** while dm̂/dt stays within ±" + StrFormat("%.2f", m.certified_rate) +
           " kg/s: P(m) affine in m (no common P)";
  }
  return "**no**: no Lyapunov function found (no common P, no affine P(m))";
}

std::string RangeCell(double lo, double hi, bool lo_open, bool hi_open, const char* unit) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return "**no**: unstable at the nominal model";
  const std::string range = std::string(lo_open ? "≤ " : "") + StrFormat("%.3g", lo) + " … " +
                            (hi_open ? "≥ " : "") + StrFormat("%.3g", hi) + " " + unit;
  return lo_open && hi_open ? "the whole scan, " + range : range;
}

// The range every mass of the grid tolerates: the intersection of the rows' ranges.
template <typename Member>
std::string CommonRangeCell(const std::vector<UncertaintyRow>& rows, Member member,
                            const char* unit) {
  double lo = -std::numeric_limits<double>::infinity(), hi = -lo;
  bool lo_open = true, hi_open = true;
  for (const UncertaintyRow& r : rows) {
    const ToleratedRange& t = r.*member;
    if (!std::isfinite(t.lo) || !std::isfinite(t.hi)) return RangeCell(kNaN, kNaN, 0, 0, unit);
    if (t.lo > lo) lo = t.lo, lo_open = t.lo_open;
    if (t.hi < hi) hi = t.hi, hi_open = t.hi_open;
  }
  return RangeCell(lo, hi, lo_open, hi_open, unit);
}

std::string BandwidthCell(const std::vector<UncertaintyRow>& rows, double flown) {
  double worst = 0.0, at = 0.0;
  for (const UncertaintyRow& r : rows) {
    if (!std::isfinite(r.min_attitude_frequency)) return "**no**: unstable even at 3000 rad/s";
    if (r.min_attitude_frequency > worst) worst = r.min_attitude_frequency, at = r.payload_mass;
  }
  return StrFormat("%.2f", worst) + " rad/s (at " + StrFormat("%g", at) + " kg): the flown " +
         StrFormat("%g", flown) + " rad/s is " + StrFormat("%.1f", flown / worst) + "× that";
}

template <typename Member>
std::string DiskCell(const std::vector<DiskMarginRow>& rows, Member member) {
  const DiskMargin* worst = nullptr;
  double at = 0.0;
  for (const DiskMarginRow& r : rows) {
    const DiskMargin& d = r.*member;
    if (worst == nullptr || d.alpha < worst->alpha) worst = &d, at = r.payload_mass;
  }
  if (worst == nullptr) return "n/a";
  const std::string upper =
      std::isfinite(worst->gain_upper) ? StrFormat("%.3g", worst->gain_upper) : "∞";
  return "α = " + StrFormat("%.2f", worst->alpha) + " (at " + StrFormat("%g", at) +
         " kg): gain × [" + StrFormat("%.2g", worst->gain_lower) + ", " + upper + "] with ±" +
         StrFormat("%.1f", worst->phase_degrees) + "°";
}

void WriteTable(const Guarantees& g, std::ostringstream& md) {
  const GuaranteesOptions& o = g.options;
  const std::string full = "[" + StrFormat("%g", o.mass_min) + ", " + StrFormat("%g", o.mass_max);
  const std::string inner =
      "[" + StrFormat("%g", o.inner_min) + ", " + StrFormat("%g", o.mass_max) + "] kg";
  const std::string grid = StrFormat("%g", o.inner_min) + "–" + StrFormat("%g", o.mass_max) +
                           " kg every " + StrFormat("%g", o.grid_step) + " kg";
  md << "| guarantee |";
  for (const ScheduleGuarantees& s : g.schedules) md << " " << s.name << " |";
  md << "\n|---|";
  for (size_t i = 0; i < g.schedules.size(); ++i) md << "---|";
  md << "\n";
  auto row = [&](const std::string& what, auto cell) {
    md << "| " << what << " |";
    for (const ScheduleGuarantees& s : g.schedules) md << " " << cell(s) << " |";
    md << "\n";
  };
  row("1. Stable at every mass of the grid " + StrFormat("%g", o.mass_min) + "–" +
          StrFormat("%g", o.mass_max) + " kg every " + StrFormat("%g", o.grid_step) + " kg",
      [](const ScheduleGuarantees& s) { return GridCell(s.grid); });
  row("2. Stable at every mass of " + full + "] kg (continuum)",
      [](const ScheduleGuarantees& s) { return ContinuumCell(s.continuum); });
  row("2′. … of " + inner,
      [](const ScheduleGuarantees& s) { return ContinuumCell(s.continuum_inner); });
  row("3. Stable while m̂(t) moves in " + full + "] kg",
      [](const ScheduleGuarantees& s) { return MovingCell(s.moving); });
  row("3′. … in " + inner, [](const ScheduleGuarantees& s) { return MovingCell(s.moving_inner); });
  const double flown = g.nominal.attitude_frequency;
  row("4. Smallest attitude bandwidth ω_att that keeps the loop stable (worst mass of " + grid +
          ")",
      [&](const ScheduleGuarantees& s) { return BandwidthCell(s.uncertainty, flown); });
  row("5. True cable length tolerated at every mass of " + grid + " (controller assumes " +
          StrFormat("%g", g.nominal.assumed_cable_length) + " m)",
      [](const ScheduleGuarantees& s) {
        return CommonRangeCell(s.uncertainty, &UncertaintyRow::cable_length, "m");
      });
  row("6. True quadrotor mass tolerated (controller assumes " +
          StrFormat("%g", g.nominal.assumed_quadrotor_mass) + " kg)",
      [](const ScheduleGuarantees& s) {
        return CommonRangeCell(s.uncertainty, &UncertaintyRow::quadrotor_mass, "kg");
      });
  row("7. Disk margin at the collective thrust (smallest over " + grid + ")",
      [](const ScheduleGuarantees& s) { return DiskCell(s.disk_margins, &DiskMarginRow::thrust); });
  row("8. Disk margin at the horizontal acceleration command (x; y is equal)",
      [](const ScheduleGuarantees& s) {
        return DiskCell(s.disk_margins, &DiskMarginRow::x_acceleration);
      });
  md << "\n";
}

void WriteHowToRead(const Guarantees& g, std::ostringstream& md) {
  const GuaranteesOptions& o = g.options;
  md << "How to read the rows. *Stable* means every eigenvalue λ of the linear closed loop has "
        "Re λ < −σ, σ = "
     << StrFormat("%g", o.margin)
     << " 1/s, i.e. small errors about the trajectory decay; *margin* is the distance of the "
        "slowest eigenvalue from the imaginary axis.\n\n"
        "- **1** evaluates the schedule at each grid mass and checks the Routh–Hurwitz "
        "conditions of A2 (eq. 70): it says nothing between grid points.\n"
        "- **2** proves the same 14 conditions at *every* mass of the interval: on each piece "
        "of the schedule they are polynomials in the mass, bounded below by their Bernstein "
        "coefficients in outward-rounded interval arithmetic, so the proof survives rounding. "
        "The number is the smallest condition's proven lower bound (its scale depends on the "
        "condition: what matters is its sign).\n"
        "- **3** covers the flights as flown: the gains follow the estimate m̂(t) while it "
        "moves, and a loop stable at every frozen mass can still diverge when the mass moves "
        "fast. A common quadratic Lyapunov function V = xᵀPx, found with the semidefinite "
        "solver CSDP and checked in interval arithmetic, decreases however fast m̂ moves; "
        "without one, P(m) affine in m gives the largest certified rate |dm̂/dt|.\n"
        "- **4–6** use the 16-state hover loop with the attitude dynamics (K_R, K_Ω at ω_att, "
        "ζ = "
     << StrFormat("%g", g.nominal.attitude_damping)
     << ") that rows 1–3 idealise away, and a plant whose cable length or quadrotor mass "
        "differs from the controller's model; ranges are scanned over a factor 10 either side "
        "of the nominal value (“≤ a” or “≥ b”: still stable at the end of the scan), at ω_att = "
     << StrFormat("%g", g.nominal.attitude_frequency) << " rad/s.\n"
     << "- **7–8** are disk margins (Seiler, Packard and Gahinet, 2020): each loop, broken at "
        "one input, stays stable for any gain factor in the range and, at the same time, any "
        "phase change up to the angle shown.\n\n";
}

void WriteRates(const Guarantees& g, std::ostringstream& md) {
  if (g.rates.empty()) return;
  const GuaranteesOptions& o = g.options;
  md << "**The rate the estimator produces.** In the var-param flights of Table 3 (the estimate "
        "starts at m̂(0) = "
     << StrFormat("%g", g.initial_estimate) << " kg) the largest |dm̂/dt| between log "
     << "samples is ";
  double worst = 0.0, latest_inner = 0.0;
  for (size_t i = 0; i < g.rates.size(); ++i) {
    const EstimateRate& r = g.rates[i];
    md << (i ? (i + 1 == g.rates.size() ? " and " : ", ") : "") << StrFormat("%.2f", r.max_rate)
       << " kg/s (" << r.title << ", at " << StrFormat("%.2f", r.at_time) << " s)";
    worst = std::max(worst, r.max_rate);
    if (std::isfinite(r.inner_time)) latest_inner = std::max(latest_inner, r.inner_time);
  }
  md << ". Row 3′ covers a rate-limited schedule once m̂ ≥ " << StrFormat("%g", o.inner_min)
     << " kg, which every flight reaches within " << StrFormat("%.2f", latest_inner)
     << " s; before that only a schedule with row 3 certified at any rate is covered.";
  for (const ScheduleGuarantees& s : g.schedules) {
    if (s.moving_inner.common_pass || !(s.moving_inner.certified_rate > 0.0)) continue;
    md << " " << s.name << ": the certified " << StrFormat("%.2f", s.moving_inner.certified_rate)
       << " kg/s is " << StrFormat("%.1f", s.moving_inner.certified_rate / worst)
       << "× the largest rate flown.";
  }
  md << "\n\n";
}

void WriteLimits(std::ostringstream& md) {
  md << "**What none of these covers.** All rows are about the loop linearised about the "
        "trajectory: they prove that *small* errors decay, not that a large initial swing or "
        "position offset is recovered (that is a region of attraction: `slung verify SCHEDULE "
        "--region-of-attraction m` estimates it from flights, empirically, `docs/stability.md` "
        "§15). Rows 1–3 and 7–8 "
        "assume a perfect attitude loop (rows 4–6 do not); none includes thrust saturation, "
        "wind, sensor noise, a slack cable or the estimator's own error dynamics (m̂ is "
        "treated as an input that moves, not as a state). Methods, and the tests that check "
        "each: `docs/stability.md` §8, §11–14 and §16. Each row is `slung verify SCHEDULE` with "
        "`--masses`, `--continuum a:b`, `--moving-estimate a:b`, `--model-uncertainty` or "
        "`--disk-margins`.\n\n";
}

std::vector<Figure> MarginFigures(const Guarantees& g) {
  Figure bandwidth{
      "Smallest attitude bandwidth for stability", "payload mass [kg]", "omega_att [rad/s]", {}};
  Figure disk{"Disk margin alpha (larger is more robust)", "payload mass [kg]", "alpha", {}};
  for (const ScheduleGuarantees& s : g.schedules) {
    PlotSeries b{s.name, {}, {}};
    for (const UncertaintyRow& r : s.uncertainty) {
      b.x.push_back(r.payload_mass);
      b.y.push_back(r.min_attitude_frequency);
    }
    bandwidth.series.push_back(b);
    PlotSeries thrust{s.name + ", thrust", {}, {}}, accel{s.name + ", x acceleration", {}, {}};
    for (const DiskMarginRow& r : s.disk_margins) {
      thrust.x.push_back(r.payload_mass);
      thrust.y.push_back(r.thrust.alpha);
      accel.x.push_back(r.payload_mass);
      accel.y.push_back(r.x_acceleration.alpha);
    }
    disk.series.push_back(thrust);
    disk.series.push_back(accel);
  }
  return {bandwidth, disk};
}

void WriteFigure(const Guarantees& g, const std::string& directory, bool figures,
                 std::ostringstream& md, ReportSection* section) {
  namespace fs = std::filesystem;
  if (!figures) return;
  if (!IsGnuplotAvailable()) {
    md << "**Figure skipped:** gnuplot ('" << GnuplotExecutable() << "') could not be run.\n";
    return;
  }
  const fs::path dir = fs::path(directory) / "figures";
  std::error_code ec;
  fs::create_directories(dir, ec);
  try {
    PngOptions options;
    options.columns = 2;
    options.panel_height = 380;
    options.title = "Robustness of the linear loop over payload mass";
    RenderPng(MarginFigures(g), (dir / "guarantees-margins.png").string(), options);
    section->figures = {
        {"figures/guarantees-margins.png",
         "Left: the smallest attitude natural frequency ω_att (ζ = " +
             StrFormat("%g", g.nominal.attitude_damping) +
             ") above which the full hover loop is stable, per mass (rows 4); the flights use " +
             StrFormat("%g", g.nominal.attitude_frequency) +
             " rad/s. Right: disk margins α of the thrust and horizontal-acceleration loops "
             "(rows 7–8)."}};
  } catch (const GnuplotError& e) {
    md << "**Figure skipped:** gnuplot failed: " << e.what() << "\n";
  }
}

}  // namespace

EstimateRate MaxEstimateRate(const TimeSeries& log, double inner_min) {
  const int c = log.ColumnIndex("m_hat");
  EstimateRate r;
  r.inner_time = kNaN;
  for (int k = 0; k < log.size(); ++k) {
    const double m = log.value(k, c);
    if (!std::isfinite(r.inner_time) && m >= inner_min) r.inner_time = log.time(k);
    if (k == 0) continue;
    const double dt = log.time(k) - log.time(k - 1);
    if (!(dt > 0.0)) continue;
    const double rate = std::abs(m - log.value(k - 1, c)) / dt;
    if (rate > r.max_rate) r.max_rate = rate, r.at_time = log.time(k);
  }
  return r;
}

Guarantees ComputeGuarantees(const std::vector<ReproductionCase>& flown,
                             std::shared_ptr<const GainSchedule> designed,
                             const std::string& designed_name, const GuaranteesOptions& options) {
  std::vector<NamedSchedule> schedules;
  if (designed) schedules.push_back({designed_name, std::move(designed)});
  return ComputeGuarantees(flown, schedules, options);
}

Guarantees ComputeGuarantees(const std::vector<ReproductionCase>& flown,
                             const std::vector<NamedSchedule>& designed,
                             const GuaranteesOptions& options) {
  if (flown.empty()) throw std::invalid_argument("ComputeGuarantees: no cases");
  const GuaranteesOptions& o = options;
  if (!(o.mass_min >= 0.0 && o.inner_min >= o.mass_min && o.mass_max > o.inner_min &&
        o.grid_step > 0.0 && o.margin >= 0.0 && std::isfinite(o.mass_max + o.margin))) {
    throw std::invalid_argument(
        "ComputeGuarantees: expected 0 <= mass_min <= inner_min < mass_max, grid_step > 0, "
        "margin >= 0");
  }
  Guarantees g;
  g.options = o;
  const Scenario& first = flown.front().var_param.scenario;
  g.nominal = NominalFullLoop(first);
  g.initial_estimate = first.initial_mass_estimate;
  if (!first.gain_schedule) throw std::invalid_argument("ComputeGuarantees: no schedule flown");
  g.schedules.push_back(Certify("Table 2", first.gain_schedule, g.nominal, o));
  for (const NamedSchedule& d : designed) {
    if (!d.schedule) throw std::invalid_argument("ComputeGuarantees: no schedule for " + d.name);
    g.schedules.push_back(Certify(d.name, d.schedule, g.nominal, o));
  }
  for (const ReproductionCase& rc : flown) {
    EstimateRate r = MaxEstimateRate(rc.var_param.result.log, o.inner_min);
    r.title = rc.paper.title;
    g.rates.push_back(r);
  }
  return g;
}

ReportSection GuaranteesSection(const Guarantees& g, const std::string& report_directory,
                                bool figures) {
  ReportSection section;
  section.title = kGuaranteesTitle;
  std::ostringstream md;
  md << "The flights above show what happened in " << g.rates.size()
     << (g.rates.size() == 1 ? " flight" : " flights")
     << " per schedule. This section states what is *proven* about the var-param controller's "
        "closed loop with each gain schedule, for every payload mass of the range and not only "
        "the masses flown.\n\n";
  WriteTable(g, md);
  WriteHowToRead(g, md);
  WriteRates(g, md);
  WriteLimits(md);
  WriteFigure(g, report_directory, figures, md, &section);
  section.markdown = md.str();
  return section;
}

}  // namespace slung
