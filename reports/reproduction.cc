#include "reports/reproduction.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "analysis/gnuplot.h"
#include "analysis/time_series_csv.h"
#include "analysis/time_series_math.h"
#include "closed_loop/closed_loop.h"
#include "common/atomic_file.h"
#include "config/smc_setup.h"
#include "systems/controllers/paper_gain_schedule.h"
#include "systems/math/so3.h"
#include "systems/plant/slung_load_state.h"
#include "systems/simulation/simulator.h"

namespace slung {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
constexpr double kTransient = 5.0;  // s: "converge in 5 s" (paper Sec. IV-A)
const char* const kChannels[5] = {"x", "y", "z", "alpha", "beta"};
const char* const kChannelSymbols[5] = {"η_x", "η_y", "η_z", "η_α", "η_β"};

double Eta(const IaeRatios& r, int channel) {
  switch (channel) {
    case 0:
      return r.x;
    case 1:
      return r.y;
    case 2:
      return r.z;
    case 3:
      return r.alpha;
    default:
      return r.beta;
  }
}

const ChannelMetrics& Channel(const RunMetrics& m, int channel) {
  switch (channel) {
    case 0:
      return m.x;
    case 1:
      return m.y;
    case 2:
      return m.z;
    case 3:
      return m.alpha;
    default:
      return m.beta;
  }
}

std::string Format(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, value);
  return buffer;
}

int ResolveJobs(int jobs) {
  if (jobs > 0) return jobs;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw == 0 ? 1 : static_cast<int>(hw);
}

// Runs task(i) for i in [0, n) on `jobs` threads; rethrows the exception of the lowest i that
// failed, so the error reported does not depend on scheduling.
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
  const int threads = std::max(1, std::min(jobs, n));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

// One flight, sampled at the logger's instants for the channels the log does not carry.
ReproductionFlight Fly(const Scenario& scenario) {
  const auto start = std::chrono::steady_clock::now();
  ReproductionFlight flight;
  flight.scenario = scenario;
  ClosedLoop loop = BuildClosedLoop(scenario, /*log=*/true);
  Simulator simulator(*loop.diagram, nullptr, scenario.integrator);
  const LeafSystem& controller = *loop.position_controller;
  const OutputPort& attitude_port = controller.GetOutputPort("desired_attitude");
  const InputPort& reference_port = controller.GetInputPort("reference");
  flight.extra = TimeSeries(4, {"attitude_error", "x_c", "y_c", "z_c"});
  const double period = scenario.log_period;
  const long samples = static_cast<long>(std::floor(scenario.duration / period + 1e-9)) + 1;
  flight.extra.Reserve(static_cast<int>(samples));
  Eigen::VectorXd row(4);
  for (long k = 0; k < samples; ++k) {
    if (k == 0) {
      simulator.Initialize();
    } else {
      simulator.AdvanceTo(static_cast<double>(k) * period);
    }
    const Context& root = simulator.get_context();
    const Context& c = loop.diagram->GetSubsystemContext(controller, root);
    const Eigen::VectorXd& rd = attitude_port.Eval(c);
    const Eigen::VectorXd& reference = reference_port.Eval(c);
    const Context& pc = loop.diagram->GetSubsystemContext(*loop.plant, root);
    const Eigen::VectorXd& x = loop.plant->state_output().Eval(pc);
    const Eigen::Matrix3d r = QuaternionToRotation(x.segment<4>(SlungLoadState::kQuaternion));
    const Eigen::Matrix3d r_d = Eigen::Map<const Eigen::Matrix3d>(rd.data());
    row[0] = RotationAngle(r.transpose() * r_d);
    row.tail<3>() = reference.head<3>();
    flight.extra.Append(root.get_time(), row);
  }
  if (simulator.get_context().get_time() < scenario.duration) {
    simulator.AdvanceTo(scenario.duration);
  }
  FlightResult& result = flight.result;
  result.log = loop.logger->FindLog(simulator.get_context());
  result.statistics = simulator.statistics();
  result.integrator = simulator.integrator().description();
  result.simulated_time = simulator.get_context().get_time();
  MetricsOptions metrics;
  metrics.payload_mass = scenario.vehicle.payload_mass;
  flight.metrics = ComputeRunMetrics(result.log, metrics);
  const int qx = result.log.ColumnIndex("qx"), qy = result.log.ColumnIndex("qy");
  for (int k = 0; k < result.log.size(); ++k) {
    const double a = result.log.value(k, qx), b = result.log.value(k, qy);
    const double cos_tilt = std::clamp(1.0 - 2.0 * (a * a + b * b), -1.0, 1.0);
    flight.peak_tilt = std::max(flight.peak_tilt, std::acos(cos_tilt));
  }
  result.wall_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return flight;
}

// ---------------------------------------------------------------------------------------------
// Report text: one builder emits Markdown and HTML from the same calls, so they cannot drift.

std::string HtmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// The inline Markdown this report uses (**bold**, `code`, [text](url)) as HTML.
std::string InlineHtml(const std::string& markdown) {
  std::string s = HtmlEscape(markdown);
  s = std::regex_replace(s, std::regex("\\*\\*([^*]+)\\*\\*"), "<strong>$1</strong>");
  s = std::regex_replace(s, std::regex("\\*([^*]+)\\*"), "<em>$1</em>");
  s = std::regex_replace(s, std::regex("`([^`]+)`"), "<code>$1</code>");
  s = std::regex_replace(s, std::regex("\\[([^\\]]+)\\]\\(([^)]+)\\)"), "<a href=\"$2\">$1</a>");
  return s;
}

std::string Base64(const std::string& bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) |
                       (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += table[(v >> 6) & 63];
    out += table[v & 63];
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) |
                       (static_cast<unsigned char>(bytes[i + 1]) << 8);
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += table[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

class ReportBuilder {
 public:
  explicit ReportBuilder(const std::string& title) {
    md_ += "# " + title + "\n\n";
    html_ += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
             HtmlEscape(title) +
             "</title>\n<style>\n"
             "body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;"
             "line-height:1.45;color:#222}\n"
             "table{border-collapse:collapse;margin:1em 0}th,td{border:1px solid #bbb;"
             "padding:3px 8px;text-align:right}th{background:#eee}td:first-child,th:first-child"
             "{text-align:left}\n"
             "code,pre{background:#f4f4f4}pre{padding:.6em;overflow-x:auto;font-size:85%}\n"
             "img{max-width:100%;border:1px solid #ddd}figure{margin:1.5em 0}"
             "figcaption{font-size:90%;color:#444}\n"
             ".yes{color:#060;font-weight:bold}.no{color:#a00;font-weight:bold}\n"
             "</style>\n</head>\n<body>\n<h1>" +
             HtmlEscape(title) + "</h1>\n";
  }

  void Heading(int level, const std::string& text) {
    md_ += std::string(level, '#') + " " + text + "\n\n";
    html_ += "<h" + std::to_string(level) + ">" + InlineHtml(text) + "</h" + std::to_string(level) +
             ">\n";
  }
  void Paragraph(const std::string& text) {
    md_ += text + "\n\n";
    html_ += "<p>" + InlineHtml(text) + "</p>\n";
  }
  void Bullets(const std::vector<std::string>& items) {
    html_ += "<ul>\n";
    for (const std::string& item : items) {
      md_ += "- " + item + "\n";
      html_ += "<li>" + InlineHtml(item) + "</li>\n";
    }
    md_ += "\n";
    html_ += "</ul>\n";
  }
  void Table(const std::vector<std::string>& header,
             const std::vector<std::vector<std::string>>& rows) {
    md_ += "|";
    html_ += "<table>\n<tr>";
    for (const std::string& h : header) {
      md_ += " " + h + " |";
      html_ += "<th>" + InlineHtml(h) + "</th>";
    }
    md_ += "\n|";
    html_ += "</tr>\n";
    for (size_t i = 0; i < header.size(); ++i) md_ += i == 0 ? "---|" : "---:|";
    md_ += "\n";
    for (const auto& row : rows) {
      md_ += "|";
      html_ += "<tr>";
      for (const std::string& cell : row) {
        md_ += " " + cell + " |";
        std::string h = InlineHtml(cell);
        if (cell == "yes") h = "<span class=\"yes\">yes</span>";
        if (cell == "no") h = "<span class=\"no\">no</span>";
        html_ += "<td>" + h + "</td>";
      }
      md_ += "\n";
      html_ += "</tr>\n";
    }
    md_ += "\n";
    html_ += "</table>\n";
  }
  // `relative` is the path beside report.md; `png` the file's bytes for the HTML.
  void Image(const std::string& relative, const std::string& png, const std::string& caption) {
    md_ += "![" + caption + "](" + relative + ")\n\n*" + caption + "*\n\n";
    html_ += "<figure><img alt=\"" + HtmlEscape(caption) + "\" src=\"data:image/png;base64," +
             Base64(png) + "\"><figcaption>" + InlineHtml(caption) + "</figcaption></figure>\n";
  }
  // A ReportSection body: verbatim into Markdown, the documented subset into HTML.
  void Markdown(const std::string& body) {
    const size_t end = body.find_last_not_of('\n');
    md_ += (end == std::string::npos ? "" : body.substr(0, end + 1)) + "\n\n";
    std::vector<std::string> lines;
    std::istringstream in(body);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    const auto cells = [](const std::string& row) {
      std::vector<std::string> out;
      std::string s = row.substr(1);
      if (!s.empty() && s.back() == '|') s.pop_back();
      std::istringstream l(s);
      for (std::string cell; std::getline(l, cell, '|');) {
        const size_t a = cell.find_first_not_of(' '), b = cell.find_last_not_of(' ');
        out.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
      }
      return out;
    };
    std::string paragraph;
    const auto flush = [&]() {
      if (!paragraph.empty()) html_ += "<p>" + InlineHtml(paragraph) + "</p>\n";
      paragraph.clear();
    };
    for (size_t i = 0; i < lines.size();) {
      const std::string& line = lines[i];
      if (line.find_first_not_of(' ') == std::string::npos) {
        flush();
        ++i;
      } else if (line[0] == '#') {
        flush();
        const size_t level = line.find_first_not_of('#');
        const std::string text = level == std::string::npos ? "" : line.substr(level + 1);
        const std::string h = std::to_string(std::min<size_t>(level, 6));
        html_ += "<h" + h + ">" + InlineHtml(text) + "</h" + h + ">\n";
        ++i;
      } else if (line.rfind("- ", 0) == 0) {
        flush();
        html_ += "<ul>\n";
        for (; i < lines.size() && lines[i].rfind("- ", 0) == 0; ++i) {
          html_ += "<li>" + InlineHtml(lines[i].substr(2)) + "</li>\n";
        }
        html_ += "</ul>\n";
      } else if (line[0] == '|') {
        flush();
        html_ += "<table>\n<tr>";
        for (const std::string& c : cells(line)) html_ += "<th>" + InlineHtml(c) + "</th>";
        html_ += "</tr>\n";
        ++i;
        if (i < lines.size() && lines[i].find_first_not_of("|:- ") == std::string::npos) ++i;
        for (; i < lines.size() && !lines[i].empty() && lines[i][0] == '|'; ++i) {
          html_ += "<tr>";
          for (const std::string& c : cells(lines[i])) html_ += "<td>" + InlineHtml(c) + "</td>";
          html_ += "</tr>\n";
        }
        html_ += "</table>\n";
      } else {
        paragraph += (paragraph.empty() ? "" : " ") + line;
        ++i;
      }
    }
    flush();
  }
  void Code(const std::string& summary, const std::string& text) {
    md_ += "<details><summary>" + summary + "</summary>\n\n```json\n" + text +
           "\n```\n\n</details>\n\n";
    html_ += "<details><summary>" + HtmlEscape(summary) + "</summary><pre>" + HtmlEscape(text) +
             "</pre></details>\n";
  }

  std::string markdown() const { return md_; }
  std::string html() const { return html_ + "</body>\n</html>\n"; }

 private:
  std::string md_;
  std::string html_;
};

// ---------------------------------------------------------------------------------------------
// Figures.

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

struct FigureJob {
  std::vector<Figure> panels;
  PngOptions options;
  std::string file;     // name under figures/
  std::string caption;  // report caption
  int case_index = 0;
};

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

std::vector<FigureJob> MakeFigureJobs(const std::vector<ReproductionCase>& cases) {
  std::vector<FigureJob> jobs;
  const std::string var_label = "var-param";
  const std::string smc_label = "SMC + ZVD shaper";
  for (size_t c = 0; c < cases.size(); ++c) {
    const ReproductionCase& rc = cases[c];
    const TimeSeries& v = rc.var_param.result.log;
    const TimeSeries& s = rc.smc.result.log;
    const TimeSeries& se = rc.smc.extra;
    const TimeSeries& ve = rc.var_param.extra;
    const std::string where = rc.paper.title + " (paper " + rc.paper.paper_figure + ")";
    {
      FigureJob job;
      job.case_index = static_cast<int>(c);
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
        f.series.push_back({var_label, Times(v), ColumnVector(v, axis)});
        f.series.push_back({smc_label, Times(s), ColumnVector(s, axis)});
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
        f.series.push_back({var_label, Times(v), ColumnVector(v, label, kRadToDeg)});
        f.series.push_back({smc_label, Times(s), ColumnVector(s, label, kRadToDeg)});
        job.panels.push_back(f);
      }
      jobs.push_back(job);
    }
    {
      FigureJob job;
      job.case_index = static_cast<int>(c);
      job.file = rc.paper.name + "-b-errors.png";
      job.caption = "Position error e_p = p_q − p_d and attitude error ∠(R_dᵀR), " + where + ".";
      job.options.columns = 2;
      job.options.title = "Position error and attitude error: " + rc.paper.title;
      for (const std::string axis : {"x", "y", "z"}) {
        Figure f;
        f.title = "position error e_" + axis;
        f.xlabel = "time [s]";
        f.ylabel = "e_" + axis + " [m]";
        f.series.push_back({var_label, Times(v), ErrorVector(v, axis)});
        f.series.push_back({smc_label, Times(s), ErrorVector(s, axis)});
        job.panels.push_back(f);
      }
      Figure f;
      f.title = "attitude error";
      f.xlabel = "time [s]";
      f.ylabel = "angle of R_d^T R [deg]";
      f.series.push_back({var_label, Times(ve), ColumnVector(ve, "attitude_error", kRadToDeg)});
      f.series.push_back({smc_label, Times(se), ColumnVector(se, "attitude_error", kRadToDeg)});
      job.panels.push_back(f);
      jobs.push_back(job);
    }
    {
      FigureJob job;
      job.case_index = static_cast<int>(c);
      job.file = rc.paper.name + "-c-mass.png";
      job.caption = "Payload mass estimate m̂ (eq. 69, sign corrected), " + where + ".";
      job.options.panel_height = 360;
      Figure f;
      f.title = "Mass estimate: " + rc.paper.title;
      f.xlabel = "time [s]";
      f.ylabel = "payload mass [kg]";
      const std::vector<double> t = Times(v);
      f.series.push_back({var_label, t, ColumnVector(v, "m_hat")});
      f.series.push_back({smc_label, Times(s), ColumnVector(s, "m_hat")});
      f.series.push_back(
          {"true payload mass", t, std::vector<double>(t.size(), rc.paper.payload_mass)});
      job.panels.push_back(f);
      jobs.push_back(job);
    }
  }
  for (FigureJob& job : jobs) {
    for (Figure& f : job.panels) PadForLegend(&f);
  }
  return jobs;
}

std::string SideWord(double eta) { return eta < 1.0 ? "var-param" : "SMC"; }
std::string Better(double eta) { return eta < 1.0 ? "var-param controller" : "SMC"; }

// Swing IAE during the first `split` seconds (the transient) and after it.
std::pair<double, double> SplitSwingIae(const TimeSeries& log, const std::string& channel,
                                        double split) {
  const int c = log.ColumnIndex(channel);
  const double t0 = log.time(0), t1 = log.time(log.size() - 1);
  return {IntegrateChannel(log, c, Integrand::kAbs, t0, t0 + split),
          IntegrateChannel(log, c, Integrand::kAbs, t0 + split, t1)};
}

}  // namespace

// -----------------------------------------------------------------------------------------------

const std::vector<PaperCase>& PaperCases() {
  static const std::vector<PaperCase> cases = {
      {"p2p-0.5",
       "point to point (Sec. IV-A), 0.5 kg",
       false,
       0.5,
       {0.65, 0.65, 0.51, 2.30, 2.30},
       "Fig. 3"},
      {"p2p-1",
       "point to point (Sec. IV-A), 1 kg",
       false,
       1.0,
       {0.67, 0.67, 0.29, 1.38, 1.39},
       "Fig. 4"},
      {"helix-0.5",
       "helix (Sec. IV-B), 0.5 kg",
       true,
       0.5,
       {0.04, 0.03, 0.39, 0.52, 0.74},
       "Fig. 5"},
      {"helix-1", "helix (Sec. IV-B), 1 kg", true, 1.0, {0.06, 0.06, 0.07, 0.63, 0.79}, "Fig. 6"},
  };
  return cases;
}

std::string PaperCaseNames() {
  std::string names;
  for (const PaperCase& c : PaperCases()) names += (names.empty() ? "" : ", ") + c.name;
  return names;
}

Scenario MakePaperScenario(const PaperCase& paper_case, ControllerType controller) {
  Scenario s;
  const std::string mass = paper_case.payload_mass == 1.0 ? "1kg" : "0.5kg";
  s.name = std::string(paper_case.helix ? "paper-helix-" : "paper-p2p-") + mass;
  s.vehicle.payload_mass = paper_case.payload_mass;
  s.controller = controller;
  s.gain_schedule = std::make_shared<PaperGainSchedule>();
  if (paper_case.helix) {
    s.initial_position = Eigen::Vector3d(1.0, 0.0, 0.0);  // p_0 of Sec. IV-B
    s.trajectory.type = TrajectorySpec::Type::kHelix;
    s.trajectory.helix = HelixParameters{};  // r = 1 m, ω = 0.3 rad/s, v_z = 0.3 m/s
  } else {
    s.initial_position = Eigen::Vector3d::Zero();
    s.trajectory.type = TrajectorySpec::Type::kSetPoint;
    s.trajectory.set_point = Eigen::Vector3d::Ones();
  }
  return s;
}

std::vector<ReproductionCase> RunReproduction(const ReproductionOptions& options) {
  std::vector<PaperCase> selected;
  if (options.cases.empty()) {
    selected = PaperCases();
  } else {
    for (const std::string& name : options.cases) {
      const auto& all = PaperCases();
      const auto it =
          std::find_if(all.begin(), all.end(), [&](const PaperCase& c) { return c.name == name; });
      if (it == all.end()) {
        throw std::invalid_argument("unknown case '" + name + "' (valid: " + PaperCaseNames() +
                                    ")");
      }
      selected.push_back(*it);
    }
  }
  std::vector<ReproductionCase> cases(selected.size());
  for (size_t i = 0; i < selected.size(); ++i) cases[i].paper = selected[i];
  const int flights = static_cast<int>(2 * cases.size());
  std::mutex mutex;
  int done = 0;
  ParallelFor(flights, ResolveJobs(options.jobs), [&](int i) {
    ReproductionCase& rc = cases[i / 2];
    const ControllerType type = i % 2 == 0 ? ControllerType::kVarParam : ControllerType::kSmc;
    const std::string controller = ControllerTypeName(type);
    ReproductionFlight flight = Fly(MakePaperScenario(rc.paper, type));
    const std::string message = rc.paper.name + " " + controller + ": " +
                                Format("%.1f", flight.result.simulated_time) + " s simulated in " +
                                Format("%.2f", flight.result.wall_time) + " s wall (" +
                                std::to_string(flight.result.statistics.steps) + " steps)";
    (i % 2 == 0 ? rc.var_param : rc.smc) = std::move(flight);
    std::lock_guard<std::mutex> lock(mutex);
    ++done;
    if (options.progress) {
      options.progress("[" + std::to_string(done) + "/" + std::to_string(flights) + "] " + message);
    }
  });
  for (ReproductionCase& rc : cases) {
    rc.eta = ComputeIaeRatios(rc.var_param.result.log, rc.smc.result.log);
  }
  return cases;
}

std::string FormatTable3Csv(const std::vector<ReproductionCase>& cases) {
  std::string csv =
      "channel,case,trajectory,payload_mass_kg,iae_var_param,iae_smc,eta_measured,eta_paper,"
      "better_measured,better_paper,same_side_of_1\n";
  for (int ch = 0; ch < 5; ++ch) {
    for (const ReproductionCase& rc : cases) {
      const double measured = Eta(rc.eta, ch);
      const double paper = rc.paper.paper_eta[ch];
      csv += std::string(kChannels[ch]) + "," + rc.paper.name + "," +
             (rc.paper.helix ? "helix" : "point_to_point") + "," +
             Format("%g", rc.paper.payload_mass) + "," +
             Format("%.6g", Channel(rc.var_param.metrics, ch).iae) + "," +
             Format("%.6g", Channel(rc.smc.metrics, ch).iae) + "," + Format("%.4f", measured) +
             "," + Format("%.2f", paper) + "," + SideWord(measured) + "," + SideWord(paper) + "," +
             ((measured < 1.0) == (paper < 1.0) ? "yes" : "no") + "\n";
    }
  }
  return csv;
}

ReportFiles WriteReproductionReport(const std::vector<ReproductionCase>& cases,
                                    const std::string& directory, const ReportOptions& options) {
  namespace fs = std::filesystem;
  ReportFiles files;
  const auto path = [&](const std::string& name) { return (fs::path(directory) / name).string(); };
  auto progress = [&](const std::string& m) {
    if (options.progress) options.progress(m);
  };

  files.table3 = path("table3.csv");
  WriteFileAtomically(files.table3, FormatTable3Csv(cases));
  std::error_code ec;
  fs::create_directories(path("runs"), ec);
  if (ec) throw FileError(path("runs"), ec.message());
  for (const ReproductionCase& rc : cases) {
    for (const auto* f : {&rc.var_param, &rc.smc}) {
      const std::string file =
          path("runs/" + rc.paper.name + "-" + ControllerTypeName(f->scenario.controller) + ".csv");
      WriteCsv(file, f->result.log);
      files.runs.push_back(file);
    }
  }

  // Figures.
  std::vector<FigureJob> jobs = MakeFigureJobs(cases);
  std::vector<std::string> rendered(jobs.size());
  if (!options.figures) {
    files.figures_skipped = true;
    files.figures_note = "figures were not requested (--no-figures)";
  } else if (!IsGnuplotAvailable()) {
    files.figures_skipped = true;
    files.figures_note = "gnuplot ('" + GnuplotExecutable() +
                         "') could not be run, so no figures were rendered; install gnuplot "
                         "(or point SLUNG_GNUPLOT at it) and run again";
  } else {
    fs::create_directories(path("figures"), ec);
    if (ec) throw FileError(path("figures"), ec.message());
    progress("rendering " + std::to_string(jobs.size()) + " figures with gnuplot");
    try {
      ParallelFor(static_cast<int>(jobs.size()), ResolveJobs(options.jobs), [&](int i) {
        const std::string file = path("figures/" + jobs[i].file);
        RenderPng(jobs[i].panels, file, jobs[i].options);
        rendered[i] = file;
      });
    } catch (const GnuplotError& e) {
      files.figures_skipped = true;
      files.figures_note = std::string("gnuplot failed, figures skipped: ") + e.what();
    }
    if (!files.figures_skipped) files.figures = rendered;
  }

  // The report.
  int same = 0;
  std::vector<std::string> reproduced, not_reproduced;
  for (int ch = 0; ch < 5; ++ch) {
    for (const ReproductionCase& rc : cases) {
      const double m = Eta(rc.eta, ch), p = rc.paper.paper_eta[ch];
      const std::string cell = std::string(kChannelSymbols[ch]) + ", " + rc.paper.name +
                               " (measured " + Format("%.2f", m) + ", paper " + Format("%.2f", p) +
                               ")";
      if ((m < 1.0) == (p < 1.0)) {
        ++same;
        reproduced.push_back(cell);
      } else {
        not_reproduced.push_back(cell + ": the " + Better(m) +
                                 " has the smaller IAE here; in the paper it was the " + Better(p));
      }
    }
  }
  const int total = static_cast<int>(5 * cases.size());

  ReportBuilder r("slung: reproduction of Table 3 and Figs. 3–6");
  r.Paragraph(
      "Paper: *Parameter Adaptive Control for a Quadrotor With a Suspended Unknown Payload "
      "Under External Disturbance*. Its parameter-adaptive controller (**var-param**: eqs. "
      "50–52, 67–69, Table 2 gains, in-flight mass estimate) is compared with its baseline, a "
      "sliding-mode controller with an input shaper on the reference (**SMC**), by the IAE "
      "ratio η = ∫|e_var| dt / ∫|e_smc| dt of eq. (95): η < 1 means the var-param controller "
      "has the smaller error. How to read this report: `docs/report.md`; the SMC and shaper "
      "design: `docs/baseline.md`; every departure from the printed paper: "
      "`docs/paper-errata.md` (paths in the slung source tree).");

  r.Heading(2, "Result");
  r.Paragraph("**" + std::to_string(same) + " of " + std::to_string(total) +
              " cells of Table 3 fall on the same side of 1 as in the paper.**");
  if (!not_reproduced.empty()) {
    r.Paragraph("Cells that do **not** reproduce the paper's pattern:");
    r.Bullets(not_reproduced);
  } else {
    r.Paragraph("Every cell reproduces the paper's pattern.");
  }
  r.Paragraph("Cells that reproduce it:");
  r.Bullets(reproduced);
  r.Paragraph(
      "How the baseline was tuned matters: the SMC here is given exactly the var-param "
      "controller's linearised closed loop at hover (Table 2 at 0.75 kg), so the differences "
      "come from what each method adds (mass-scheduled gains; switching term and input shaper). "
      "Without the shaper the two controllers are nearly indistinguishable, and an SMC about "
      "1.5× faster, using the same peak tilt as the var-param controller, has the smaller x and "
      "y IAE in the point-to-point flights (`docs/baseline.md` §7).");
  r.Paragraph(
      "The magnitudes are not expected to match: the paper does not publish the SMC's gains, "
      "the shaper's parameters, the attitude gains, the initial mass estimate or the horizon, "
      "and its drag law is not implementable as printed. slung chooses each on stated grounds "
      "(below); only the side of 1 is a like-for-like comparison.");

  r.Heading(2, "Table 3: measured and published η");
  {
    std::vector<std::string> header = {"η"};
    for (const ReproductionCase& rc : cases) header.push_back(rc.paper.name + " measured");
    for (const ReproductionCase& rc : cases) header.push_back(rc.paper.name + " paper");
    std::vector<std::vector<std::string>> rows;
    for (int ch = 0; ch < 5; ++ch) {
      std::vector<std::string> row = {kChannelSymbols[ch]};
      for (const ReproductionCase& rc : cases) {
        const double m = Eta(rc.eta, ch), p = rc.paper.paper_eta[ch];
        row.push_back(Format("%.2f", m) + ((m < 1.0) == (p < 1.0) ? "" : " ✗"));
      }
      for (const ReproductionCase& rc : cases)
        row.push_back(Format("%.2f", rc.paper.paper_eta[ch]));
      rows.push_back(row);
    }
    r.Table(header, rows);
    r.Paragraph(
        "✗: on the other side of 1 from the paper. The same numbers, with the IAE of "
        "each controller, are in `table3.csv`.");
  }

  r.Heading(2, "Per-flight metrics");
  r.Paragraph(
      "Errors are e_p = p_q − p_d against the unshaped desired trajectory p_d (the task), and "
      "the swing angles α, β against 0. Definitions: `docs/analysis.md`. Settling: 2 % of the "
      "peak position-error norm; steady state: the last 2 s.");
  for (const ReproductionCase& rc : cases) {
    r.Heading(3, rc.paper.title);
    const RunMetrics& a = rc.var_param.metrics;
    const RunMetrics& b = rc.smc.metrics;
    auto row2 = [&](const std::string& name, double va, double vb, const char* fmt) {
      auto cell = [&](double x) { return std::isfinite(x) ? Format(fmt, x) : "n/a"; };
      return std::vector<std::string>{name, cell(va), cell(vb)};
    };
    std::vector<std::vector<std::string>> rows;
    for (int ch = 0; ch < 5; ++ch) {
      const std::string unit = ch < 3 ? " [m s]" : " [rad s]";
      rows.push_back(row2(std::string("IAE ") + kChannels[ch] + unit, Channel(a, ch).iae,
                          Channel(b, ch).iae, "%.4f"));
    }
    rows.push_back(row2("position IAE ∫‖e_p‖ dt [m s]", a.position_iae, b.position_iae, "%.4f"));
    rows.push_back({"settling time [s]",
                    a.settled ? Format("%.2f", a.settling_time) : "not settled",
                    b.settled ? Format("%.2f", b.settling_time) : "not settled"});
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
    r.Table({"metric", "var-param", "SMC"}, rows);
  }

  r.Heading(2, "Figures (paper Figs. 3–6)");
  if (files.figures_skipped) {
    r.Paragraph("**Figures skipped:** " + files.figures_note +
                ". The tables above and `table3.csv` do not depend on them; the flights' "
                "logs are in `runs/`.");
  } else {
    for (size_t i = 0; i < jobs.size(); ++i) {
      if (i % 3 == 0) r.Heading(3, cases[jobs[i].case_index].paper.title);
      r.Image("figures/" + jobs[i].file, ReadFile(rendered[i]), jobs[i].caption);
    }
  }

  for (const ReportSection& section : options.sections) {
    r.Heading(2, section.title);
    r.Markdown(section.markdown);
    for (const ReportFigure& figure : section.figures) {
      const std::string file = path(figure.path);
      if (fs::is_regular_file(file)) {
        r.Image(figure.path, ReadFile(file), figure.caption);
      } else {
        r.Paragraph("*Figure `" + figure.path + "` is missing:* " + figure.caption);
      }
    }
  }

  r.Heading(2, "Parameters");
  if (!cases.empty()) {
    const Scenario& smc = cases[0].smc.scenario;
    const SlidingModeDesign d = ResolveSmcDesign(smc);
    const SlidingModeGains g = ResolveSmcGains(smc);
    const ResolvedShaper shaper = ResolveSmcShaper(smc);
    double delay = 0.0;
    for (size_t i = 0; i < shaper.impulses.times.size(); ++i) {
      delay += shaper.impulses.amplitudes[i] * shaper.impulses.times[i];
    }
    std::string amplitudes, times;
    for (size_t i = 0; i < shaper.impulses.times.size(); ++i) {
      amplitudes += (i ? ", " : "") + Format("%.4f", shaper.impulses.amplitudes[i]);
      times += (i ? ", " : "") + Format("%.4f", shaper.impulses.times[i]);
    }
    r.Paragraph(
        "Both controllers fly the same vehicle (m_q = " + Format("%g", smc.vehicle.quadrotor_mass) +
        " kg, L = " + Format("%g", smc.vehicle.cable_length) +
        " m, J = diag(11.9, 11.9, 20.8)·10⁻³ kg m²), drag (eq. 94 as linear + quadratic drag, "
        "μ1 = " +
        Format("%g", smc.drag_mu1) + ", μ2 = " + Format("%g", smc.drag_mu2) +
        "), attitude controller (eq. 21, ω_n = " + Format("%g", smc.attitude_natural_frequency) +
        " rad/s, ζ = " + Format("%g", smc.attitude_damping_ratio) +
        ") and mass estimator (eq. 69 sign-corrected, k_m from Table 2, m̂(0) = " +
        Format("%g", smc.initial_mass_estimate) + " kg), for " + Format("%g", smc.duration) +
        " s from rest with the payload hanging straight down.");
    r.Bullets({
        "**var-param**: Table 2 gains evaluated at the current estimate m̂.",
        "**SMC** (`docs/baseline.md`): sliding surfaces s = ė + λe + c₁θ̇ + c₀θ per horizontal "
        "axis (θ = (β, −α)) and s_z = ė_z + λ_z e_z, reaching law ṡ = −K sat(s/φ), equivalent "
        "control from the var-param model with m̂. Gains chosen so that the SMC's linearised "
        "closed loop at hover equals the var-param's at m_p = " +
            Format("%g", smc.smc.design_mass) + " kg (the middle of the payload range): " +
            "sliding pole ω_p = " + Format("%.4f", d.position_bandwidth) +
            " rad/s, swing mode ω_s = " + Format("%.4f", d.swing_frequency) +
            " rad/s with ζ_s = " + Format("%.4f", d.swing_damping) +
            ", reaching rate κ_h = " + Format("%.4f", d.horizontal_reaching_rate) +
            " 1/s; λ_z = " + Format("%.4f", d.vertical_bandwidth) +
            ", κ_z = " + Format("%.4f", d.vertical_reaching_rate) + " 1/s. Surface: λ = " +
            Format("%.4f", g.lambda_horizontal) + " 1/s, c₁ = " + Format("%.4f", g.swing_rate) +
            " m, c₀ = " + Format("%.4f", g.swing_angle) + " m/s. Switching gains K = (" +
            Format("%g", g.switching_gain.x()) + ", " + Format("%g", g.switching_gain.y()) + ", " +
            Format("%g", g.switching_gain.z()) + ") m/s², boundary layers φ = (" +
            Format("%.4f", g.boundary_layer.x()) + ", " + Format("%.4f", g.boundary_layer.y()) +
            ", " + Format("%.4f", g.boundary_layer.z()) + ") m/s.",
        "**Input shaper** (SMC only): " + shaper.type +
            " on the SMC's closed-loop swing mode (ω = " + Format("%.4f", shaper.frequency) +
            " rad/s, ζ = " + Format("%.4f", shaper.damping) + "), amplitudes A = (" + amplitudes +
            "), times t = (" + times + ") s, mean delay Σ A_i t_i = " + Format("%.3f", delay) +
            " s; it shapes p_d, ṗ_d and p̈_d alike (history sampled every " +
            Format("%.5f", shaper.sample_period) + " s).",
        "Integrator: " + cases[0].smc.result.integrator + "; log every " +
            Format("%g", smc.log_period) + " s.",
    });
    r.Paragraph(
        "Departures from the printed paper (details and the tests that show each: "
        "`docs/paper-errata.md`): the swing-model misprints of eqs. (3), (12)–(13), (40), (42) "
        "are corrected; eq. (51) uses the estimate m̂; the estimator sign of eq. (69) is "
        "corrected (the printed one is unstable); eq. (19) compares rates in one frame; "
        "eq. (94) is used as linear + quadratic drag in speed; the SMC law of Sec. IV is garbled "
        "and replaced by the law above; values the paper does not give (attitude gains, SMC and "
        "shaper parameters, m̂(0) = 0, the 20 s horizon, zero initial swing) are chosen as stated "
        "in `docs/scenarios.md` and `docs/baseline.md`.");
    r.Paragraph("The resolved scenario of every flight (every parameter actually used):");
    for (const ReproductionCase& rc : cases) {
      for (const auto* f : {&rc.var_param, &rc.smc}) {
        r.Code(rc.paper.name + " " + ControllerTypeName(f->scenario.controller),
               ScenarioToJson(f->scenario).dump(2));
      }
    }
  }
  r.Paragraph("Files: `table3.csv`, `runs/<case>-<controller>.csv` (trajectory.csv columns), " +
              std::string(files.figures_skipped ? "" : "`figures/*.png`, ") +
              "`report.md` (figures beside it) and `report.html` (figures embedded).");

  files.markdown = path("report.md");
  files.html = path("report.html");
  WriteFileAtomically(files.markdown, r.markdown());
  WriteFileAtomically(files.html, r.html());
  return files;
}

}  // namespace slung
