#include "reports/sweep_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <stdexcept>

#include "analysis/gnuplot.h"
#include "common/atomic_file.h"
#include "common/string_format.h"
#include "common/version.h"
#include "config/scenario_keys.h"

namespace slung {
namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

nlohmann::json Num(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

bool Flew(const SweepFlight& f) { return f.status == "ok" || f.status == "threshold"; }

std::string Describe(const SweepParameter& p) {
  switch (p.distribution) {
    case SweepParameter::Distribution::kUniform:
      return "uniform(" + FormatNumber("%.6g", p.a) + ", " + FormatNumber("%.6g", p.b) + ")";
    case SweepParameter::Distribution::kLogUniform:
      return "log_uniform(" + FormatNumber("%.6g", p.a) + ", " + FormatNumber("%.6g", p.b) + ")";
    case SweepParameter::Distribution::kNormal:
      return "normal(mean " + FormatNumber("%.6g", p.a) + ", std " + FormatNumber("%.6g", p.b) +
             ")";
    case SweepParameter::Distribution::kChoice:
    case SweepParameter::Distribution::kGrid: {
      std::string s = p.distribution == SweepParameter::Distribution::kChoice ? "choice" : "grid";
      s += " of " + std::to_string(p.values.size()) + ": ";
      for (size_t k = 0; k < p.values.size() && k < 8; ++k) {
        s += (k ? ", " : "") + p.values[k].ToString();
      }
      if (p.values.size() > 8) s += ", ...";
      return s;
    }
  }
  return "";
}

nlohmann::json StatsJson(const SampleStatistics& s) {
  return {{"count", s.count},  {"non_finite", s.non_finite}, {"mean", Num(s.mean)},
          {"std", Num(s.std)}, {"min", Num(s.min)},          {"p5", Num(s.p5)},
          {"p25", Num(s.p25)}, {"p50", Num(s.p50)},          {"p75", Num(s.p75)},
          {"p95", Num(s.p95)}, {"max", Num(s.max)}};
}

std::string JsonNumber(const nlohmann::json& j, const char* format = "%.4g") {
  return j.is_number() ? FormatNumber(format, j.get<double>()) : "–";
}

// Mean and 5/95 % percentiles of y in bins of x: each distinct x if there are at most 20,
// else 10 bins holding equal counts (x of a bin: the mean of its x).
std::vector<PlotSeries> BinnedSeries(std::vector<std::pair<double, double>> points) {
  std::sort(points.begin(), points.end());
  std::vector<std::vector<std::pair<double, double>>> bins;
  std::vector<double> distinct;
  for (const auto& p : points) {
    if (distinct.empty() || distinct.back() != p.first) distinct.push_back(p.first);
  }
  if (distinct.size() <= 20) {
    for (const auto& p : points) {
      if (bins.empty() || bins.back().back().first != p.first) bins.emplace_back();
      bins.back().push_back(p);
    }
  } else {
    const size_t n = points.size(), count = 10;
    for (size_t b = 0; b < count; ++b) {
      bins.emplace_back(points.begin() + static_cast<long>(b * n / count),
                        points.begin() + static_cast<long>((b + 1) * n / count));
    }
  }
  PlotSeries mean{"mean", {}, {}}, low{"5 %", {}, {}}, high{"95 %", {}, {}};
  for (const auto& bin : bins) {
    if (bin.empty()) continue;
    double sx = 0;
    std::vector<double> ys;
    for (const auto& [x, y] : bin) {
      sx += x;
      ys.push_back(y);
    }
    const double x = sx / static_cast<double>(bin.size());
    const SampleStatistics s = ComputeSampleStatistics(ys);
    mean.x.push_back(x);
    mean.y.push_back(s.mean);
    low.x.push_back(x);
    low.y.push_back(s.p5);
    high.x.push_back(x);
    high.y.push_back(s.p95);
  }
  return {mean, low, high};
}

PlotSeries Histogram(const std::vector<double>& values) {
  PlotSeries h{"flights", {}, {}};
  const double lo = *std::min_element(values.begin(), values.end());
  const double hi = *std::max_element(values.begin(), values.end());
  const int bins =
      std::clamp(static_cast<int>(std::sqrt(static_cast<double>(values.size()))), 5, 30);
  const double width = hi > lo ? (hi - lo) / bins : std::max(1e-12, std::abs(lo) * 1e-3 + 1e-12);
  std::vector<int> counts(bins, 0);
  for (double v : values) {
    const int b = hi > lo ? std::min(bins - 1, static_cast<int>((v - lo) / width)) : 0;
    ++counts[b];
  }
  // A step outline: up and down at every bin edge.
  h.x.push_back(lo);
  h.y.push_back(0);
  for (int b = 0; b < bins; ++b) {
    const double left = lo + b * width, right = lo + (b + 1) * width;
    h.x.push_back(left);
    h.y.push_back(counts[b]);
    h.x.push_back(right);
    h.y.push_back(counts[b]);
  }
  h.x.push_back(lo + bins * width);
  h.y.push_back(0);
  return h;
}

// An axis label: the metric's name with its unit (docs/sweeps.md lists the metrics).
std::string MetricLabel(const std::string& metric) {
  static const std::map<std::string, std::string> units = {{"position_iae", "m·s"},
                                                           {"iae_x", "m·s"},
                                                           {"iae_y", "m·s"},
                                                           {"iae_z", "m·s"},
                                                           {"iae_alpha", "rad·s"},
                                                           {"iae_beta", "rad·s"},
                                                           {"final_position_error", "m"},
                                                           {"steady_state_position_error", "m"},
                                                           {"settling_time", "s"},
                                                           {"overshoot_percent", "%"},
                                                           {"peak_swing", "rad"},
                                                           {"residual_swing", "rad"},
                                                           {"thrust_effort", "N²·s"},
                                                           {"final_mass_estimate", "kg"},
                                                           {"relative_mass_error", "1"},
                                                           {"solver_steps", "steps"},
                                                           {"peak_tension", "N"},
                                                           {"slack_time", "s"},
                                                           {"slack_intervals", "count"},
                                                           {"impact_energy", "J"}};
  const auto it = units.find(metric);
  return it == units.end() ? metric : metric + " [" + it->second + "]";
}

// A swept key with the unit of the scenario key table, e.g. "payload.mass [kg]".
std::string ParameterLabel(const std::string& key) {
  for (const ScenarioKey& k : ScenarioKeys()) {
    if (key == k.path && k.unit[0] != '\0') return key + " [" + k.unit + "]";
  }
  return key;
}

std::string SafeName(const std::string& key) {
  std::string s = key;
  for (char& c : s) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-') c = '_';
  }
  return s;
}

}  // namespace

double Percentile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return kNaN;
  const double h = (static_cast<double>(sorted.size()) - 1.0) * p;
  const size_t lo = static_cast<size_t>(std::floor(h));
  const size_t hi = std::min(sorted.size() - 1, lo + 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

SampleStatistics ComputeSampleStatistics(std::vector<double> values) {
  SampleStatistics s;
  std::vector<double> finite;
  for (double v : values) {
    if (std::isfinite(v)) {
      finite.push_back(v);
    } else {
      ++s.non_finite;
    }
  }
  s.count = static_cast<int>(finite.size());
  if (finite.empty()) {
    s.mean = s.std = s.min = s.p5 = s.p25 = s.p50 = s.p75 = s.p95 = s.max = kNaN;
    return s;
  }
  std::sort(finite.begin(), finite.end());
  double sum = 0;
  for (double v : finite) sum += v;
  s.mean = sum / s.count;
  double ss = 0;
  for (double v : finite) ss += (v - s.mean) * (v - s.mean);
  s.std = s.count > 1 ? std::sqrt(ss / (s.count - 1)) : kNaN;  // sample standard deviation
  s.min = finite.front();
  s.max = finite.back();
  s.p5 = Percentile(finite, 0.05);
  s.p25 = Percentile(finite, 0.25);
  s.p50 = Percentile(finite, 0.50);
  s.p75 = Percentile(finite, 0.75);
  s.p95 = Percentile(finite, 0.95);
  return s;
}

std::string FormatSweepCsv(const SweepCampaign& campaign, const std::vector<SweepFlight>& flights) {
  const SweepConfig& c = campaign.config();
  // Appended piece by piece: g++ 12 reports a false -Wrestrict for "," + std::string.
  std::string csv = "index,seed,status";
  auto field = [&csv](const std::string& s) {
    csv += ',';
    csv += s;
  };
  for (const SweepParameter& p : c.parameters) field(CsvField(p.key));
  for (const std::string& m : c.metrics) field(m);
  csv += ",reason\n";
  for (const SweepFlight& f : flights) {
    csv += std::to_string(f.index);
    field(std::to_string(f.seed));
    field(f.status);
    for (const SweepValue& v : campaign.ParameterValues(f.index)) field(CsvField(v.ToString()));
    for (double m : f.metrics) field(FormatNumber("%.10g", m));
    field(CsvField(f.reason));
    csv += '\n';
  }
  return csv;
}

nlohmann::json MakeSweepSummary(const SweepCampaign& campaign,
                                const std::vector<SweepFlight>& flights) {
  const SweepConfig& c = campaign.config();
  nlohmann::json j;
  j["sweep"] = fs::path(c.source).filename().string();
  j["scenario"] = fs::path(c.scenario_path).filename().string();
  j["hash"] = c.hash;
  j["slung"] = SlungBuildJson();
  j["mode"] = c.mode == SweepConfig::Mode::kGrid ? "grid" : "monte_carlo";
  j["seed"] = c.seed;
  j["flights"] = c.flights;
  if (c.mode == SweepConfig::Mode::kGrid) j["repeats"] = c.repeats;
  nlohmann::json parameters = nlohmann::json::array();
  for (const SweepParameter& p : c.parameters) {
    parameters.push_back({{"key", p.key}, {"values", Describe(p)}});
  }
  j["parameters"] = parameters;
  std::map<std::string, int> counts = {{"ok", 0}, {"threshold", 0}, {"failed", 0}, {"invalid", 0}};
  for (const SweepFlight& f : flights) ++counts[f.status];
  j["counts"] = counts;
  const int valid = static_cast<int>(flights.size()) - counts["invalid"];
  j["failure_rate"] =
      valid > 0
          ? nlohmann::json(static_cast<double>(counts["failed"] + counts["threshold"]) / valid)
          : nlohmann::json(nullptr);
  nlohmann::json limits = nlohmann::json::object();
  for (const auto& [name, limit] : c.failure_limits) limits[name] = limit;
  j["failure_limits"] = limits;
  nlohmann::json metrics = nlohmann::json::object();
  for (size_t k = 0; k < c.metrics.size(); ++k) {
    std::vector<double> values;
    for (const SweepFlight& f : flights) {
      if (Flew(f)) values.push_back(f.metrics[k]);
    }
    metrics[c.metrics[k]] = StatsJson(ComputeSampleStatistics(values));
  }
  j["metrics"] = metrics;  // a JSON object: keys sorted; metric_names keeps the chosen order
  j["metric_names"] = c.metrics;
  // Per-value means of parameters with few distinct values (grid axes, choices).
  nlohmann::json by_parameter = nlohmann::json::array();
  std::vector<std::vector<SweepValue>> values(flights.size());
  for (size_t i = 0; i < flights.size(); ++i)
    values[i] = campaign.ParameterValues(flights[i].index);
  for (size_t p = 0; p < c.parameters.size(); ++p) {
    std::vector<SweepValue> distinct;
    for (const auto& v : values) {
      if (std::find(distinct.begin(), distinct.end(), v[p]) == distinct.end()) {
        distinct.push_back(v[p]);
      }
      if (distinct.size() > 50) break;
    }
    if (distinct.size() > 50) continue;
    nlohmann::json rows = nlohmann::json::array();
    for (const SweepValue& d : distinct) {
      int n = 0, failed = 0;
      std::vector<std::vector<double>> per_metric(c.metrics.size());
      for (size_t i = 0; i < flights.size(); ++i) {
        if (!(values[i][p] == d)) continue;
        ++n;
        if (flights[i].status == "failed" || flights[i].status == "threshold") ++failed;
        if (!Flew(flights[i])) continue;
        for (size_t k = 0; k < c.metrics.size(); ++k)
          per_metric[k].push_back(flights[i].metrics[k]);
      }
      nlohmann::json means = nlohmann::json::object();
      for (size_t k = 0; k < c.metrics.size(); ++k) {
        means[c.metrics[k]] = Num(ComputeSampleStatistics(per_metric[k]).mean);
      }
      rows.push_back({{"value", d.is_number ? nlohmann::json(d.number) : nlohmann::json(d.text)},
                      {"flights", n},
                      {"failed", failed},
                      {"mean", means}});
    }
    by_parameter.push_back({{"key", c.parameters[p].key}, {"values", rows}});
  }
  j["by_parameter"] = by_parameter;
  nlohmann::json not_ok = nlohmann::json::array();
  for (const SweepFlight& f : flights) {
    if (f.status == "ok") continue;
    if (not_ok.size() >= 20) break;
    not_ok.push_back({{"index", f.index}, {"status", f.status}, {"reason", f.reason}});
  }
  j["not_ok"] = not_ok;
  return j;
}

std::string FormatSweepSummaryMarkdown(const nlohmann::json& s) {
  std::string md = "# Campaign " + s["sweep"].get<std::string>() + "\n\n";
  md += "Scenario `" + s["scenario"].get<std::string>() + "`, mode " +
        s["mode"].get<std::string>() + ", seed " + std::to_string(s["seed"].get<std::uint64_t>()) +
        ", " + std::to_string(s["flights"].get<int>()) + " flights (sweep hash " +
        s["hash"].get<std::string>() + ").\n\n";
  if (s.contains("slung")) {
    md += "Written by slung " + s["slung"]["version"].get<std::string>() + " (source " +
          s["slung"]["commit"].get<std::string>() + ").\n\n";
  }
  md += "| parameter | values |\n|---|---|\n";
  for (const auto& p : s["parameters"]) {
    md += "| `" + p["key"].get<std::string>() + "` | " + p["values"].get<std::string>() + " |\n";
  }
  md += "\n## Outcome\n\n| status | flights |\n|---|---|\n";
  for (const char* k : {"ok", "threshold", "failed", "invalid"}) {
    md += std::string("| ") + k + " | " + std::to_string(s["counts"][k].get<int>()) + " |\n";
  }
  md += "\nFailure rate (failed + threshold over flights with a valid scenario): " +
        (s["failure_rate"].is_number()
             ? FormatNumber("%.4g", 100.0 * s["failure_rate"].get<double>()) + " %"
             : std::string("–")) +
        ".\n";
  if (!s["failure_limits"].empty()) {
    md += "Failure limits:";
    for (const auto& [name, limit] : s["failure_limits"].items()) {
      md += " `" + name + "` ≤ " + FormatNumber("%.6g", limit.get<double>()) + ";";
    }
    md.back() = '.';
    md += "\n";
  }
  md +=
      "\n## Metrics over the flights that flew\n\n"
      "| metric | n | not finite | mean | std | min | 5 % | 25 % | median | 75 % | 95 % | max |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::vector<std::string> names = s["metric_names"].get<std::vector<std::string>>();
  for (const std::string& name : names) {
    const nlohmann::json& m = s["metrics"][name];
    md += "| " + name + " | " + std::to_string(m["count"].get<int>()) + " | " +
          std::to_string(m["non_finite"].get<int>());
    for (const char* k : {"mean", "std", "min", "p5", "p25", "p50", "p75", "p95", "max"}) {
      md += " | " + JsonNumber(m[k]);
    }
    md += " |\n";
  }
  if (names.size() > 6) names.resize(6);  // keeps the tables readable; summary.json has all
  for (const auto& p : s["by_parameter"]) {
    md +=
        "\n## Mean metrics by `" + p["key"].get<std::string>() + "`\n\n| value | flights | failed";
    for (const std::string& n : names) md += " | " + n;
    md += " |\n|---|---|---";
    for (size_t k = 0; k < names.size(); ++k) md += "|---";
    md += "|\n";
    for (const auto& row : p["values"]) {
      md += "| " +
            (row["value"].is_number() ? FormatNumber("%.6g", row["value"].get<double>())
                                      : row["value"].get<std::string>()) +
            " | " + std::to_string(row["flights"].get<int>()) + " | " +
            std::to_string(row["failed"].get<int>());
      for (const std::string& n : names) md += " | " + JsonNumber(row["mean"][n]);
      md += " |\n";
    }
  }
  if (!s["not_ok"].empty()) {
    md +=
        "\n## Flights that are not ok (first 20)\n\n| flight | status | reason |\n|---|---|---|\n";
    for (const auto& f : s["not_ok"]) {
      std::string reason = f["reason"].get<std::string>();
      std::replace(reason.begin(), reason.end(), '|', '/');
      md += "| " + std::to_string(f["index"].get<int>()) + " | " + f["status"].get<std::string>() +
            " | " + reason + " |\n";
    }
  }
  return md;
}

SweepOutputFiles WriteSweepOutputs(const SweepCampaign& campaign, std::vector<SweepFlight> flights,
                                   const std::string& directory, bool plots) {
  const SweepConfig& c = campaign.config();
  std::sort(flights.begin(), flights.end(),
            [](const SweepFlight& a, const SweepFlight& b) { return a.index < b.index; });
  bool complete = flights.size() == static_cast<size_t>(c.flights);
  for (size_t i = 0; complete && i < flights.size(); ++i) {
    complete = flights[i].index == static_cast<int>(i);
  }
  if (!complete) {
    throw std::logic_error("WriteSweepOutputs: expected each of the " + std::to_string(c.flights) +
                           " flights exactly once");
  }
  SweepOutputFiles files;
  const fs::path dir(directory);
  files.csv = (dir / "flights.csv").string();
  files.summary_json = (dir / "summary.json").string();
  files.summary_md = (dir / "summary.md").string();
  WriteFileAtomically(files.csv, FormatSweepCsv(campaign, flights));
  const nlohmann::json summary = MakeSweepSummary(campaign, flights);
  WriteJson(files.summary_json, summary);
  WriteFileAtomically(files.summary_md, FormatSweepSummaryMarkdown(summary));
  if (!plots) return files;
  int flew = 0;
  for (const SweepFlight& f : flights) flew += Flew(f) ? 1 : 0;
  if (flew < 2) {
    files.plots_skipped = true;
    files.plots_note = "fewer than two flights flew: no plots";
    return files;
  }
  if (!IsGnuplotAvailable()) {
    files.plots_skipped = true;
    files.plots_note = "gnuplot not found (" + GnuplotExecutable() + "): plots skipped";
    return files;
  }
  std::error_code ec;
  fs::create_directories(dir / "plots", ec);
  PngOptions options;
  options.columns = 3;
  options.panel_height = 260;
  options.width = 1200;
  options.max_xtics = 5;
  std::vector<Figure> histograms;
  for (size_t k = 0; k < c.metrics.size(); ++k) {
    std::vector<double> v;
    for (const SweepFlight& f : flights) {
      if (Flew(f) && std::isfinite(f.metrics[k])) v.push_back(f.metrics[k]);
    }
    if (v.empty()) continue;
    histograms.push_back({c.metrics[k], MetricLabel(c.metrics[k]), "flights", {Histogram(v)}});
  }
  if (!histograms.empty()) {
    options.title = "Distribution over " + std::to_string(flew) + " flights";
    files.plots.push_back((dir / "plots" / "histograms.png").string());
    RenderPng(histograms, files.plots.back(), options);
  }
  for (size_t p = 0; p < c.parameters.size(); ++p) {
    std::vector<Figure> panels;
    for (size_t k = 0; k < c.metrics.size(); ++k) {
      std::vector<std::pair<double, double>> points;
      bool numeric = true;
      for (const SweepFlight& f : flights) {
        const SweepValue v = campaign.ParameterValues(f.index)[p];
        numeric = numeric && v.is_number;
        if (Flew(f) && v.is_number && std::isfinite(f.metrics[k])) {
          points.emplace_back(v.number, f.metrics[k]);
        }
      }
      if (!numeric) break;
      if (points.size() < 2) continue;
      panels.push_back({c.metrics[k], ParameterLabel(c.parameters[p].key),
                        MetricLabel(c.metrics[k]), BinnedSeries(points)});
    }
    if (panels.empty()) continue;
    options.title = "Metrics vs " + c.parameters[p].key + " (mean and 5-95 % band per bin)";
    files.plots.push_back(
        (dir / "plots" / ("vs_" + SafeName(c.parameters[p].key) + ".png")).string());
    RenderPng(panels, files.plots.back(), options);
  }
  return files;
}

}  // namespace slung
