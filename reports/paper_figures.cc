#include "reports/paper_figures.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <utility>

#include "common/atomic_file.h"
#include "common/parallel_for.h"

namespace slung {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
const char* const kVarLabel = "var-param";
const char* const kSmcLabel = "SMC + ZVD shaper";

std::vector<double> Times(const TimeSeries& s) { return s.times(); }

std::vector<double> ColumnVector(const TimeSeries& s, const std::string& label, double scale = 1) {
  const Eigen::VectorXd c = s.Column(label);
  std::vector<double> v(c.data(), c.data() + c.size());
  for (double& x : v) x *= scale;
  return v;
}

std::vector<double> ErrorVector(const TimeSeries& s, const std::string& axis) {
  const Eigen::VectorXd e = s.Column(axis) - s.Column(axis + "_d");
  return std::vector<double>(e.data(), e.data() + e.size());
}

// gnuplot.h has no axis-range or key-placement options, and autoscaling puts a curve that
// reaches a tic value (a set point of 1 m) on the frame. Two unlabelled one-point series (drawn
// as nothing by "with lines") widen the autoscaled y range: 5 % below the data, and enough above
// it that the legend in the top right corner sits over empty space instead of the curves.
void PadForLegend(Figure* f) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo, t0 = 0.0;
  int entries = 0;
  for (const PlotSeries& p : f->series) {
    entries += p.label.empty() ? 0 : 1;
    for (size_t k = 0; k < p.y.size(); ++k) {
      if (!std::isfinite(p.y[k])) continue;
      lo = std::min(lo, p.y[k]);
      hi = std::max(hi, p.y[k]);
    }
    if (!p.x.empty()) t0 = p.x.front();
  }
  if (!std::isfinite(lo)) return;
  const double range = hi > lo ? hi - lo : std::max(1e-3, std::abs(hi));
  // About 15 % of the data range per legend line keeps the (opaque) legend box clear of it.
  f->series.push_back({"", {t0}, {hi + (0.15 * entries + 0.1) * range}});
  f->series.push_back({"", {t0}, {lo - 0.05 * range}});
}

PaperFigure PositionAndSwing(const ReproductionCase& rc, const std::string& where) {
  const TimeSeries& v = rc.var_param.result.log;
  const TimeSeries& s = rc.smc.result.log;
  const TimeSeries& se = rc.smc.tracking;
  PaperFigure job;
  job.file = rc.paper.name + "-a-position-swing.png";
  job.caption = "Position and swing angle, " + where +
                ". The SMC follows the shaped reference (dashed); errors are measured "
                "against the unshaped p_d.";
  job.options.columns = 2;
  job.options.title = "Position and swing angle: " + rc.paper.title;
  for (const std::string axis : {"x", "y", "z"}) {
    Figure f;
    f.title = axis + " position";
    f.xlabel = "time [s]";
    f.ylabel = axis + " [m]";
    f.series.push_back({kVarLabel, Times(v), ColumnVector(v, axis)});
    f.series.push_back({kSmcLabel, Times(s), ColumnVector(s, axis)});
    f.series.push_back({"reference p_d", Times(v), ColumnVector(v, axis + "_d")});
    f.series.push_back({"SMC shaped reference", Times(se), ColumnVector(se, axis + "_c")});
    job.panels.push_back(f);
  }
  for (const auto& [label, name] :
       std::vector<std::pair<std::string, std::string>>{{"alpha", "α"}, {"beta", "β"}}) {
    Figure f;
    f.title = "swing angle " + name;
    f.xlabel = "time [s]";
    f.ylabel = name + " [deg]";
    f.series.push_back({kVarLabel, Times(v), ColumnVector(v, label, kRadToDeg)});
    f.series.push_back({kSmcLabel, Times(s), ColumnVector(s, label, kRadToDeg)});
    job.panels.push_back(f);
  }
  return job;
}

PaperFigure Errors(const ReproductionCase& rc, const std::string& where) {
  const TimeSeries& v = rc.var_param.result.log;
  const TimeSeries& s = rc.smc.result.log;
  const TimeSeries& se = rc.smc.tracking;
  const TimeSeries& ve = rc.var_param.tracking;
  PaperFigure job;
  job.file = rc.paper.name + "-b-errors.png";
  job.caption = "Position error e_p = p_q − p_d and attitude error ∠(R_dᵀR), " + where + ".";
  job.options.columns = 2;
  job.options.title = "Position error and attitude error: " + rc.paper.title;
  for (const std::string axis : {"x", "y", "z"}) {
    Figure f;
    f.title = "position error e_" + axis;
    f.xlabel = "time [s]";
    f.ylabel = "e_" + axis + " [m]";
    f.series.push_back({kVarLabel, Times(v), ErrorVector(v, axis)});
    f.series.push_back({kSmcLabel, Times(s), ErrorVector(s, axis)});
    job.panels.push_back(f);
  }
  Figure f;
  f.title = "attitude error";
  f.xlabel = "time [s]";
  f.ylabel = "angle of R_d^T R [deg]";
  f.series.push_back({kVarLabel, Times(ve), ColumnVector(ve, "attitude_error", kRadToDeg)});
  f.series.push_back({kSmcLabel, Times(se), ColumnVector(se, "attitude_error", kRadToDeg)});
  job.panels.push_back(f);
  return job;
}

PaperFigure MassEstimate(const ReproductionCase& rc, const std::string& where) {
  const TimeSeries& v = rc.var_param.result.log;
  const TimeSeries& s = rc.smc.result.log;
  PaperFigure job;
  job.file = rc.paper.name + "-c-mass.png";
  job.caption = "Payload mass estimate m̂ (eq. 69, sign corrected), " + where + ".";
  job.options.panel_height = 360;
  Figure f;
  f.title = "Mass estimate: " + rc.paper.title;
  f.xlabel = "time [s]";
  f.ylabel = "payload mass [kg]";
  const std::vector<double> t = Times(v);
  f.series.push_back({kVarLabel, t, ColumnVector(v, "m_hat")});
  f.series.push_back({kSmcLabel, Times(s), ColumnVector(s, "m_hat")});
  f.series.push_back(
      {"true payload mass", t, std::vector<double>(t.size(), rc.paper.payload_mass)});
  job.panels.push_back(f);
  return job;
}

}  // namespace

std::vector<PaperFigure> MakePaperFigures(const std::vector<ReproductionCase>& cases) {
  std::vector<PaperFigure> figures;
  for (size_t c = 0; c < cases.size(); ++c) {
    const ReproductionCase& rc = cases[c];
    const std::string where = rc.paper.title + " (paper " + rc.paper.paper_figure + ")";
    for (PaperFigure f :
         {PositionAndSwing(rc, where), Errors(rc, where), MassEstimate(rc, where)}) {
      f.case_index = static_cast<int>(c);
      for (Figure& panel : f.panels) PadForLegend(&panel);
      figures.push_back(std::move(f));
    }
  }
  return figures;
}

RenderedFigures RenderPaperFigures(const std::vector<PaperFigure>& figures,
                                   const std::string& directory, bool requested, int jobs,
                                   const std::function<void(const std::string&)>& progress) {
  namespace fs = std::filesystem;
  RenderedFigures r;
  if (!requested) {
    r.skipped = true;
    r.note = "figures were not requested (--no-figures)";
    return r;
  }
  if (!IsGnuplotAvailable()) {
    r.skipped = true;
    r.note = "gnuplot ('" + GnuplotExecutable() +
             "') could not be run, so no figures were rendered; install gnuplot "
             "(or point SLUNG_GNUPLOT at it) and run again";
    return r;
  }
  const fs::path dir = fs::path(directory) / "figures";
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw FileError(dir.string(), ec.message());
  if (progress) progress("rendering the " + std::to_string(figures.size()) + " paper figures with gnuplot");
  std::vector<std::string> rendered(figures.size());
  try {
    ParallelFor(static_cast<int>(figures.size()), jobs, [&](int i) {
      const std::string file = (dir / figures[i].file).string();
      RenderPng(figures[i].panels, file, figures[i].options);
      rendered[i] = file;
    });
  } catch (const GnuplotError& e) {
    r.skipped = true;
    r.note = std::string("gnuplot failed, figures skipped: ") + e.what();
    return r;
  }
  r.files = rendered;
  return r;
}

void AddPaperFiguresSection(const std::vector<ReproductionCase>& cases,
                            const std::vector<PaperFigure>& figures,
                            const RenderedFigures& rendered, ReportBuilder* report) {
  report->Heading(2, "Figures (paper Figs. 3–6)");
  if (rendered.skipped) {
    report->Paragraph("**Figures skipped:** " + rendered.note +
                      ". The tables above and `table3.csv` do not depend on them; the flights' "
                      "logs are in `runs/`.");
    return;
  }
  for (size_t i = 0; i < figures.size(); ++i) {
    if (i % 3 == 0) report->Heading(3, cases[figures[i].case_index].paper.title);
    report->Image("figures/" + figures[i].file, ReadFile(rendered.files[i]), figures[i].caption);
  }
}

}  // namespace slung
