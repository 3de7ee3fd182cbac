// `slung reproduce --out DIR`: the paper's Table 3 and Figs. 3–6, both controllers on the four
// cases, written as a report.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "apps/slung/cli_common.h"
#include "apps/slung/commands.h"
#include "common/staged_output.h"
#include "config/paper_cases.h"
#include "reports/reproduction_job.h"

namespace slung::cli {
namespace {

constexpr const char* kDefaultDesignedSchedule = "examples/schedules/designed.yaml";

struct ReproduceOptions {
  std::string out = "out/reproduce";
  std::vector<std::string> cases;
  int jobs = 0;
  bool no_figures = false;
  bool quiet = false;
  std::string designed_schedule;
  bool no_design = false;
  std::vector<std::string> conditions;
  bool no_conditions = false;
  bool no_guarantees = false;
  bool no_wind = false;
};

// The job's options: the checks name the command-line options, and the default inputs are
// looked for in the working directory, then in the source tree of a build-tree binary
// (SOURCE/build*/bin/slung; `make demo` runs from the source tree).
ReproductionJobOptions JobOptions(const ReproduceOptions& options) {
  for (const std::string& name : options.cases) {
    if (FindPaperCase(name) == nullptr) {
      throw BadInput{"unknown case '" + name + "' for --cases (valid: " + PaperCaseNames() + ")"};
    }
  }
  if (options.no_design && !options.designed_schedule.empty()) {
    throw BadInput{"--designed-schedule and --no-design exclude each other"};
  }
  if (options.no_conditions && !options.conditions.empty()) {
    throw BadInput{"--conditions and --no-conditions exclude each other"};
  }
  ReproductionJobOptions job;
  job.cases = options.cases;
  job.jobs = options.jobs;
  job.figures = !options.no_figures;
  job.design = !options.no_design;
  job.designed_schedule = options.designed_schedule;
  job.guarantees = !options.no_guarantees;
  job.conditions = !options.no_conditions;
  job.condition_files = options.conditions;
  job.wind = !options.no_wind;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) job.search_roots.push_back(exe.parent_path().parent_path().parent_path().string());
  if (!options.quiet) {
    job.progress = [](const std::string& message) {
      std::printf("%s\n", message.c_str());
      std::fflush(stdout);
    };
  }
  return job;
}

}  // namespace

CommandRunner AddReproduceCommand(CLI::App& app, CommandParts parts) {
  auto options = std::make_shared<ReproduceOptions>();
  CLI::App* cmd = app.add_subcommand(
      "reproduce",
      "Reproduce the paper's comparison: fly the four cases of Table 3 (point to point and "
      "helix, 0.5 and 1 kg) with the var-param controller and the SMC + input-shaper baseline, "
      "and write DIR/report.md, DIR/report.html (self-contained), DIR/table3.csv (measured and "
      "published eta for every cell, and whether they are on the same side of 1), "
      "DIR/figures/*.png (paper Figs. 3-6, rendered by gnuplot) and DIR/runs/*.csv. The report "
      "ends with a section comparing a designed gain schedule with Table 2 (gains, pole "
      "migration and stability certificate over 0-1.5 kg, IAE of the same cases).");
  if (parts == CommandParts::kSummary) return nullptr;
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
  cmd->add_option("--designed-schedule", options->designed_schedule,
                  "Gain schedule YAML compared with Table 2 in the report's design section "
                  "(default: " +
                      std::string(kDefaultDesignedSchedule) +
                      " in the working directory or the source tree; the section says it was "
                      "skipped if there is none)");
  cmd->add_flag("--no-design", options->no_design, "Leave out the design comparison section");
  cmd->add_option("--conditions", options->conditions,
                  "Scenario files flown in the report's real-flight-conditions section (default: "
                  "examples/scenarios/{gusty-wind,payload-pickup-release,"
                  "thrust-limited-heavy-payload,noisy-sensors,fast-descent-slack,"
                  "pickup-from-ground,release-mid-flight,gust-slack}.yaml in the working "
                  "directory or "
                  "the source tree)");
  cmd->add_flag("--no-conditions", options->no_conditions,
                "Leave out the real-flight-conditions section");
  cmd->add_flag("--no-guarantees", options->no_guarantees,
                "Leave out the guarantees section (what slung verify proves for Table 2 and the "
                "designed schedule)");
  cmd->add_flag("--no-wind", options->no_wind,
                "Leave out the section comparing var_param, disturbance_adaptive and smc in "
                "wind (examples/scenarios/{steady-wind-disturbance-adaptive,gusty-wind}.yaml)");
  cmd->add_flag("--quiet,-q", options->quiet, "Print only errors and the report's path");
  cmd->footer(
      "Example (the paper's four cases, a few minutes on 2 cores):\n  slung reproduce --out "
      "out/demo");
  return [options]() {
    // Every input is read before anything is flown: a bad file is bad input (exit 2), and
    // everything is written under a staging directory moved into --out at the end.
    const ReproductionJob job(JobOptions(*options));
    StagedOutput output(options->out);
    const auto start = std::chrono::steady_clock::now();
    const ReproductionJobResult result = job.Run(output.staging());
    const ReportFiles& files = result.files;
    output.Commit();
    if (files.figures_skipped && !options->no_figures) {
      std::fprintf(stderr, "slung: warning: %s\n", files.figures_note.c_str());
    }
    const Table3Agreement agreement = CountTable3Agreement(result.cases);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!options->quiet) {
      std::printf("%d of %d cells of Table 3 on the same side of 1 as the paper (%s)\n",
                  agreement.same, agreement.total, output.Final(files.table3).c_str());
      std::printf(
          "%zu figures (%zu paper, %zu in the other sections), %zu animations, %zu run logs; "
          "%.1f s wall\n",
          files.figures.size() + result.section_figures, files.figures.size(),
          result.section_figures, files.animations.size(), files.runs.size(), wall);
    }
    std::printf("%s\n", output.Final(files.html).c_str());
    return kOk;
  };
}

}  // namespace slung::cli
