// `slung reproduce --out DIR`: the paper's Table 3 and Figs. 3–6, both controllers on the four
// cases, written as a report.
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "apps/slung/cli_common.h"
#include "apps/slung/commands.h"
#include "scenario/reproduction.h"

namespace slung::cli {

CommandRunner AddReproduceCommand(CLI::App& app) {
  struct Options {
    std::string out = "out/reproduce";
    std::vector<std::string> cases;
    int jobs = 0;
    bool no_figures = false;
    bool quiet = false;
  };
  auto options = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "reproduce",
      "Reproduce the paper's comparison: fly the four cases of Table 3 (point to point and "
      "helix, 0.5 and 1 kg) with the var-param controller and the SMC + input-shaper baseline, "
      "and write DIR/report.md, DIR/report.html (self-contained), DIR/table3.csv (measured and "
      "published eta for every cell, and whether they are on the same side of 1), "
      "DIR/figures/*.png (paper Figs. 3-6, rendered by gnuplot) and DIR/runs/*.csv.");
  cmd->add_option("--out,-o", options->out, "Output directory (created if missing)")
      ->capture_default_str();
  cmd->add_option("--cases", options->cases,
                  "Comma-separated cases to run, of: " + PaperCaseNames() + " (default: all)")
      ->delimiter(',');
  cmd->add_option("--jobs,-j", options->jobs,
                  "Flights (and figure renders) run in parallel; 0: one per CPU core. The "
                  "results do not depend on it")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_flag("--no-figures", options->no_figures, "Do not render the PNG figures");
  cmd->add_flag("--quiet,-q", options->quiet, "Print only errors and the report's path");
  return [options]() {
    for (const std::string& name : options->cases) {
      bool known = false;
      for (const PaperCase& c : PaperCases()) known = known || c.name == name;
      if (!known) {
        throw BadInput{"unknown case '" + name + "' for --cases (valid: " + PaperCaseNames() + ")"};
      }
    }
    PrepareOutputDirectory(options->out);
    const auto start = std::chrono::steady_clock::now();
    auto progress = [options](const std::string& message) {
      if (options->quiet) return;
      std::printf("%s\n", message.c_str());
      std::fflush(stdout);
    };
    ReproductionOptions run;
    run.cases = options->cases;
    run.jobs = options->jobs;
    run.progress = progress;
    const std::vector<ReproductionCase> cases = RunReproduction(run);
    ReportOptions report;
    report.figures = !options->no_figures;
    report.jobs = options->jobs;
    report.progress = progress;
    const ReportFiles files = WriteReproductionReport(cases, options->out, report);
    if (files.figures_skipped && !options->no_figures) {
      std::fprintf(stderr, "slung: warning: %s\n", files.figures_note.c_str());
    }
    int same = 0, total = 0;
    for (const ReproductionCase& rc : cases) {
      const double eta[5] = {rc.eta.x, rc.eta.y, rc.eta.z, rc.eta.alpha, rc.eta.beta};
      for (int ch = 0; ch < 5; ++ch) {
        ++total;
        same += (eta[ch] < 1.0) == (rc.paper.paper_eta[ch] < 1.0);
      }
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!options->quiet) {
      std::printf("%d of %d cells of Table 3 on the same side of 1 as the paper (%s)\n", same,
                  total, files.table3.c_str());
      std::printf("%zu figures, %zu run logs; %.1f s wall\n", files.figures.size(),
                  files.runs.size(), wall);
    }
    std::printf("%s\n", files.html.c_str());
    return kOk;
  };
}

}  // namespace slung::cli
