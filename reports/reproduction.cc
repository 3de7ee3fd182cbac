#include "reports/reproduction.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "closed_loop/tracking_flight.h"
#include "common/parallel_for.h"
#include "common/string_format.h"

namespace slung {
namespace {

const char* const kChannelSymbols[5] = {"η_x", "η_y", "η_z", "η_α", "η_β"};

// One flight, with the metrics of the report.
ReproductionFlight Fly(const Scenario& scenario) {
  ReproductionFlight flight;
  flight.scenario = scenario;
  TrackingFlight flown = RunTrackingFlight(scenario);
  flight.result = std::move(flown.result);
  flight.tracking = std::move(flown.tracking);
  const TimeSeries& log = flight.result.log;
  MetricsOptions metrics;
  metrics.payload_mass = scenario.vehicle.payload_mass;
  flight.metrics = ComputeRunMetrics(log, metrics);
  const int qx = log.ColumnIndex("qx"), qy = log.ColumnIndex("qy");
  for (int k = 0; k < log.size(); ++k) {
    const double a = log.value(k, qx), b = log.value(k, qy);
    const double cos_tilt = std::clamp(1.0 - 2.0 * (a * a + b * b), -1.0, 1.0);
    flight.peak_tilt = std::max(flight.peak_tilt, std::acos(cos_tilt));
  }
  return flight;
}

std::string SideWord(double eta) { return eta < 1.0 ? "var-param" : "SMC"; }
std::string Better(double eta) { return eta < 1.0 ? "var-param controller" : "SMC"; }

void AddResultSection(const std::vector<ReproductionCase>& cases, ReportBuilder* report) {
  std::vector<std::string> reproduced, not_reproduced;
  for (int ch = 0; ch < 5; ++ch) {
    for (const ReproductionCase& rc : cases) {
      const double m = ChannelEta(rc.eta, ch), p = rc.paper.paper_eta[ch];
      const std::string cell = std::string(kChannelSymbols[ch]) + ", " + rc.paper.name +
                               " (measured " + StrFormat("%.2f", m) + ", paper " +
                               StrFormat("%.2f", p) + ")";
      if (SameSideAsPaper(rc, ch)) {
        reproduced.push_back(cell);
      } else {
        not_reproduced.push_back(cell + ": the " + Better(m) +
                                 " has the smaller IAE here; in the paper it was the " + Better(p));
      }
    }
  }
  const Table3Agreement agreement = CountTable3Agreement(cases);

  report->Heading(2, "Result");
  report->Paragraph("**" + std::to_string(agreement.same) + " of " +
                    std::to_string(agreement.total) +
                    " cells of Table 3 fall on the same side of 1 as in the paper.**");
  if (!not_reproduced.empty()) {
    report->Paragraph("Cells that do **not** reproduce the paper's pattern:");
    report->Bullets(not_reproduced);
  } else {
    report->Paragraph("Every cell reproduces the paper's pattern.");
  }
  report->Paragraph("Cells that reproduce it:");
  report->Bullets(reproduced);
  report->Paragraph(
      "How the baseline was tuned matters: the SMC here is given exactly the var-param "
      "controller's linearised closed loop at hover (Table 2 at 0.75 kg), so the differences "
      "come from what each method adds (mass-scheduled gains; switching term and input shaper). "
      "Without the shaper the two controllers are nearly indistinguishable, and an SMC about "
      "1.5× faster, using the same peak tilt as the var-param controller, has the smaller x and "
      "y IAE in the point-to-point flights (`docs/baseline.md` §7).");
  report->Paragraph(
      "The magnitudes are not expected to match: the paper does not publish the SMC's gains, "
      "the shaper's parameters, the attitude gains, the initial mass estimate or the horizon, "
      "and its drag law is not implementable as printed. slung chooses each on stated grounds "
      "(below); only the side of 1 is a like-for-like comparison.");
}

void AddTable3TableSection(const std::vector<ReproductionCase>& cases, ReportBuilder* report) {
  report->Heading(2, "Table 3: measured and published η");
  std::vector<std::string> header = {"η"};
  for (const ReproductionCase& rc : cases) header.push_back(rc.paper.name + " measured");
  for (const ReproductionCase& rc : cases) header.push_back(rc.paper.name + " paper");
  std::vector<std::vector<std::string>> rows;
  for (int ch = 0; ch < 5; ++ch) {
    std::vector<std::string> row = {kChannelSymbols[ch]};
    for (const ReproductionCase& rc : cases) {
      row.push_back(StrFormat("%.2f", ChannelEta(rc.eta, ch)) +
                    (SameSideAsPaper(rc, ch) ? "" : " ✗"));
    }
    for (const ReproductionCase& rc : cases)
      row.push_back(StrFormat("%.2f", rc.paper.paper_eta[ch]));
    rows.push_back(row);
  }
  report->Table(header, rows);
  report->Paragraph(
      "✗: on the other side of 1 from the paper. The same numbers, with the IAE of "
      "each controller, are in `table3.csv`.");
}

}  // namespace

std::vector<ReproductionCase> RunReproduction(const ReproductionOptions& options) {
  std::vector<PaperCase> selected;
  if (options.cases.empty()) selected = PaperCases();
  for (const std::string& name : options.cases) {
    const PaperCase* c = FindPaperCase(name);
    if (c == nullptr) {
      throw std::invalid_argument("unknown case '" + name + "' (valid: " + PaperCaseNames() + ")");
    }
    selected.push_back(*c);
  }
  std::vector<ReproductionCase> cases(selected.size());
  for (size_t i = 0; i < selected.size(); ++i) cases[i].paper = selected[i];
  const int flights = static_cast<int>(2 * cases.size());
  std::vector<std::string> messages(flights);
  int done = 0;
  ParallelForOptions parallel;
  parallel.jobs = options.jobs;
  if (options.progress) {
    parallel.progress = [&](int i) {
      ++done;
      options.progress(StrFormat("[%d/%d] ", done, flights) + messages[i]);
    };
  }
  ParallelFor(flights, parallel, [&](int i) {
    ReproductionCase& rc = cases[i / 2];
    const ControllerType type = i % 2 == 0 ? ControllerType::kVarParam : ControllerType::kSmc;
    const std::string controller = ControllerTypeName(type);
    ReproductionFlight flight = Fly(MakePaperScenario(rc.paper, type));
    messages[i] = rc.paper.name + " " + controller + ": " +
                  StrFormat("%.1f", flight.result.simulated_time) + " s simulated in " +
                  StrFormat("%.2f", flight.result.wall_time) + " s wall (" +
                  std::to_string(flight.result.statistics.steps) + " steps)";
    (i % 2 == 0 ? rc.var_param : rc.smc) = std::move(flight);
  });
  for (ReproductionCase& rc : cases) {
    rc.eta = ComputeIaeRatios(rc.var_param.result.log, rc.smc.result.log);
  }
  return cases;
}

const ChannelMetrics& ChannelMetricsOf(const RunMetrics& m, int channel) {
  const ChannelMetrics* const channels[5] = {&m.x, &m.y, &m.z, &m.alpha, &m.beta};
  return *channels[channel];
}

double ChannelEta(const IaeRatios& r, int channel) {
  const double eta[5] = {r.x, r.y, r.z, r.alpha, r.beta};
  return eta[channel];
}

bool SameSideAsPaper(const ReproductionCase& rc, int channel) {
  return (ChannelEta(rc.eta, channel) < 1.0) == (rc.paper.paper_eta[channel] < 1.0);
}

Table3Agreement CountTable3Agreement(const std::vector<ReproductionCase>& cases) {
  Table3Agreement a;
  for (const ReproductionCase& rc : cases) {
    for (int ch = 0; ch < 5; ++ch) {
      ++a.total;
      a.same += SameSideAsPaper(rc, ch) ? 1 : 0;
    }
  }
  return a;
}

std::string FormatTable3Csv(const std::vector<ReproductionCase>& cases) {
  std::string csv =
      "channel,case,trajectory,payload_mass_kg,iae_var_param,iae_smc,eta_measured,eta_paper,"
      "better_measured,better_paper,same_side_of_1\n";
  for (int ch = 0; ch < 5; ++ch) {
    for (const ReproductionCase& rc : cases) {
      const double measured = ChannelEta(rc.eta, ch);
      const double paper = rc.paper.paper_eta[ch];
      csv += std::string(kTable3Channels[ch]) + "," + rc.paper.name + "," +
             (rc.paper.helix ? "helix" : "point_to_point") + "," +
             StrFormat("%g", rc.paper.payload_mass) + "," +
             StrFormat("%.6g", ChannelMetricsOf(rc.var_param.metrics, ch).iae) + "," +
             StrFormat("%.6g", ChannelMetricsOf(rc.smc.metrics, ch).iae) + "," +
             StrFormat("%.4f", measured) + "," + StrFormat("%.2f", paper) + "," +
             SideWord(measured) + "," + SideWord(paper) + "," +
             (SameSideAsPaper(rc, ch) ? "yes" : "no") + "\n";
    }
  }
  return csv;
}

void AddTable3Sections(const std::vector<ReproductionCase>& cases, ReportBuilder* report) {
  AddResultSection(cases, report);
  AddTable3TableSection(cases, report);
}

}  // namespace slung
