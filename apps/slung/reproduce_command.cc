// `slung reproduce --out DIR`: the paper's Table 3 and Figs. 3–6, both controllers on the four
// cases, written as a report.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "apps/slung/cli_common.h"
#include "apps/slung/commands.h"
#include "common/staged_output.h"
#include "common/string_format.h"
#include "config/config_error.h"
#include "config/gain_schedule_yaml.h"
#include "reports/guarantees_report.h"
#include "reports/real_conditions_report.h"
#include "reports/reproduction.h"
#include "reports/reproduction_report.h"
#include "reports/schedule_comparison.h"
#include "reports/wind_comparison_report.h"

namespace slung::cli {
namespace {

constexpr const char* kDefaultDesignedSchedule = "examples/schedules/designed.yaml";

// The default designed schedule: relative to the working directory (`make demo` runs from the
// source tree), else to the source tree of a build-tree binary (SOURCE/build*/bin/slung).
std::string FindDefaultDesignedSchedule() {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_regular_file(kDefaultDesignedSchedule, ec)) return kDefaultDesignedSchedule;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return "";
  const fs::path candidate =
      exe.parent_path().parent_path().parent_path() / kDefaultDesignedSchedule;
  return fs::is_regular_file(candidate, ec) ? candidate.string() : "";
}

// The example scenarios `names`: examples/scenarios/ in the working directory, else in the
// source tree of a build-tree binary; empty if neither has all of them.
std::vector<std::string> FindExamples(const std::vector<std::string>& names) {
  namespace fs = std::filesystem;
  std::vector<fs::path> roots = {fs::path(".")};
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) roots.push_back(exe.parent_path().parent_path().parent_path());
  for (const fs::path& root : roots) {
    std::vector<std::string> files;
    for (const std::string& name : names) {
      const fs::path file = root / "examples" / "scenarios" / (name + ".yaml");
      if (fs::is_regular_file(file, ec)) files.push_back(file.lexically_normal().string());
    }
    if (files.size() == names.size()) return files;
  }
  return {};
}

}  // namespace

CommandRunner AddReproduceCommand(CLI::App& app) {
  struct Options {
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
  auto options = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "reproduce",
      "Reproduce the paper's comparison: fly the four cases of Table 3 (point to point and "
      "helix, 0.5 and 1 kg) with the var-param controller and the SMC + input-shaper baseline, "
      "and write DIR/report.md, DIR/report.html (self-contained), DIR/table3.csv (measured and "
      "published eta for every cell, and whether they are on the same side of 1), "
      "DIR/figures/*.png (paper Figs. 3-6, rendered by gnuplot) and DIR/runs/*.csv. The report "
      "ends with a section comparing a designed gain schedule with Table 2 (gains, pole "
      "migration and stability certificate over 0-1.5 kg, IAE of the same cases).");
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
    for (const std::string& name : options->cases) {
      if (FindPaperCase(name) == nullptr) {
        throw BadInput{"unknown case '" + name + "' for --cases (valid: " + PaperCaseNames() + ")"};
      }
    }
    if (options->no_design && !options->designed_schedule.empty()) {
      throw BadInput{"--designed-schedule and --no-design exclude each other"};
    }
    // Load the designed schedule before flying anything: a bad file is bad input (exit 2).
    std::string schedule_file = options->designed_schedule;
    std::string skipped;
    if (schedule_file.empty() && !options->no_design) {
      schedule_file = FindDefaultDesignedSchedule();
      if (schedule_file.empty()) {
        skipped = std::string("no --designed-schedule was given and ") + kDefaultDesignedSchedule +
                  " was found neither in the working directory nor in the source tree";
      }
    }
    std::shared_ptr<const GainSchedule> designed;
    if (!schedule_file.empty()) {
      try {
        designed = LoadGainSchedule(schedule_file);
      } catch (const ConfigError& e) {
        throw BadInput{std::string("--designed-schedule: ") + e.what()};
      }
    }
    if (options->no_conditions && !options->conditions.empty()) {
      throw BadInput{"--conditions and --no-conditions exclude each other"};
    }
    std::vector<std::string> condition_files = options->conditions;
    if (condition_files.empty() && !options->no_conditions) {
      condition_files = FindExamples(RealConditionsExampleNames());
    }
    const std::vector<std::string> wind_files =
        options->no_wind ? std::vector<std::string>{} : FindExamples(WindComparisonExampleNames());
    // Read the scenarios before flying anything: a bad file is bad input (exit 2).
    for (const std::string& file : condition_files) LoadScenario(file);
    for (const std::string& file : wind_files) LoadScenario(file);
    // Everything is written under a staging directory and moved into --out at the end.
    StagedOutput output(options->out);
    const std::string dir = output.staging();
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
    if (designed) {
      progress("design section: flying " + schedule_file + " on " + std::to_string(cases.size()) +
               " cases");
      ScheduleComparisonOptions compare;
      compare.jobs = options->jobs;
      const ScheduleComparison comparison =
          CompareSchedules(cases, designed, schedule_file, compare);
      report.sections.push_back(ScheduleComparisonSection(comparison, dir, !options->no_figures));
      if (!options->quiet) {
        const auto verdict = [](const ScheduleStability& st) {
          if (st.failed_masses.empty()) return std::string("certified");
          return StrFormat("NOT certified (fails at %zu of the masses, first %g kg)",
                           st.failed_masses.size(), st.failed_masses.front());
        };
        std::printf(
            "design section: summed IAE %.4f (Table 2) -> %.4f (designed), %.1f %% lower; "
            "over %g-%g kg designed %s with margin %.4f 1/s, Table 2 %s\n",
            comparison.reference_total_iae, comparison.designed_total_iae,
            100.0 * comparison.iae_reduction, compare.mass_min, compare.mass_max,
            verdict(comparison.designed_stability).c_str(),
            -comparison.designed_stability.max_abscissa,
            verdict(comparison.reference_stability).c_str());
      }
    } else if (!options->no_design) {
      report.sections.push_back(SkippedScheduleComparisonSection(skipped));
      if (!options->quiet) std::printf("design section skipped: %s\n", skipped.c_str());
    }
    if (!options->no_guarantees) {
      progress("guarantees section: certifying " +
               std::string(designed ? "Table 2 and " + schedule_file : "Table 2"));
      const Guarantees guarantees = ComputeGuarantees(
          cases, designed, std::filesystem::path(schedule_file).filename().string());
      report.sections.push_back(GuaranteesSection(guarantees, dir, !options->no_figures));
    }
    if (!condition_files.empty()) {
      const std::vector<RealConditionsFlight> flights =
          RunRealConditions(condition_files, options->jobs, progress);
      report.sections.push_back(RealConditionsSection(flights, dir, !options->no_figures));
    } else if (!options->no_conditions) {
      const std::string why =
          "the example scenarios (examples/scenarios/) were found neither in the working "
          "directory nor in the source tree; pass them with --conditions FILE...";
      report.sections.push_back(SkippedRealConditionsSection(why));
      if (!options->quiet) std::printf("real-conditions section skipped: %s\n", why.c_str());
    }
    if (!wind_files.empty()) {
      const std::vector<WindComparisonFlight> flights =
          RunWindComparison(wind_files, options->jobs, progress);
      report.sections.push_back(WindComparisonSection(flights, dir, !options->no_figures));
    } else if (!options->no_wind) {
      const std::string why =
          "the wind scenarios (examples/scenarios/) were found neither in the working directory "
          "nor in the source tree";
      report.sections.push_back(SkippedWindComparisonSection(why));
      if (!options->quiet) std::printf("wind section skipped: %s\n", why.c_str());
    }
    const ReportFiles files = WriteReproductionReport(cases, dir, report);
    // Counted before the commit moves them.
    size_t section_figures = 0;
    for (const ReportSection& section : report.sections) {
      for (const ReportFigure& figure : section.figures) {
        std::error_code ec;
        if (std::filesystem::exists(JoinPath(dir, figure.path), ec)) ++section_figures;
      }
    }
    output.Commit();
    if (files.figures_skipped && !options->no_figures) {
      std::fprintf(stderr, "slung: warning: %s\n", files.figures_note.c_str());
    }
    const Table3Agreement agreement = CountTable3Agreement(cases);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!options->quiet) {
      std::printf("%d of %d cells of Table 3 on the same side of 1 as the paper (%s)\n",
                  agreement.same, agreement.total, output.Final(files.table3).c_str());
      std::printf(
          "%zu figures (%zu paper, %zu in the other sections), %zu animations, %zu run logs; "
          "%.1f s wall\n",
          files.figures.size() + section_figures, files.figures.size(), section_figures,
          files.animations.size(), files.runs.size(), wall);
    }
    std::printf("%s\n", output.Final(files.html).c_str());
    return kOk;
  };
}

}  // namespace slung::cli
