#include "reports/reproduction_job.h"

#include <filesystem>
#include <stdexcept>
#include <utility>

#include "common/string_format.h"
#include "config/config_error.h"
#include "config/gain_schedule_yaml.h"
#include "config/paper_cases.h"
#include "config/scenario.h"
#include "reports/guarantees_report.h"
#include "reports/real_conditions_report.h"
#include "reports/schedule_comparison.h"
#include "reports/wind_comparison_report.h"

namespace slung {
namespace {

constexpr const char* kDefaultDesignedSchedule = "examples/schedules/designed.yaml";
constexpr const char* kDefaultConstrainedSchedule = "examples/schedules/designed-constrained.yaml";

// The first root under which every one of `relatives` is a regular file: those files, else
// none.
std::vector<std::string> FindUnderRoots(const std::vector<std::string>& roots,
                                        const std::vector<std::string>& relatives) {
  namespace fs = std::filesystem;
  for (const std::string& root : roots) {
    std::vector<std::string> files;
    std::error_code ec;
    for (const std::string& relative : relatives) {
      const fs::path file = fs::path(root) / relative;
      if (fs::is_regular_file(file, ec)) files.push_back(file.lexically_normal().string());
    }
    if (files.size() == relatives.size()) return files;
  }
  return {};
}

std::vector<std::string> FindExamples(const std::vector<std::string>& roots,
                                      const std::vector<std::string>& names) {
  std::vector<std::string> relatives;
  for (const std::string& name : names) relatives.push_back("examples/scenarios/" + name + ".yaml");
  return FindUnderRoots(roots, relatives);
}

std::string Verdict(const ScheduleStability& stability) {
  if (stability.failed_masses.empty()) return "certified";
  return StrFormat("NOT certified (fails at %zu of the masses, first %g kg)",
                   stability.failed_masses.size(), stability.failed_masses.front());
}

}  // namespace

ReproductionJob::ReproductionJob(ReproductionJobOptions options) : options_(std::move(options)) {
  for (const std::string& name : options_.cases) {
    if (FindPaperCase(name) == nullptr) {
      throw std::invalid_argument("unknown case '" + name + "' (valid: " + PaperCaseNames() + ")");
    }
  }
  if (!options_.design && !options_.designed_schedule.empty()) {
    throw std::invalid_argument("a designed schedule was given with the design section left out");
  }
  if (!options_.conditions && !options_.condition_files.empty()) {
    throw std::invalid_argument(
        "condition files were given with the real-conditions section left out");
  }
  if (options_.design) {
    schedule_file_ = options_.designed_schedule;
    if (schedule_file_.empty()) {
      const std::vector<std::string> found =
          FindUnderRoots(options_.search_roots, {kDefaultDesignedSchedule});
      if (found.empty()) {
        design_skipped_ = std::string("no --designed-schedule was given and ") +
                          kDefaultDesignedSchedule +
                          " was found neither in the working directory nor in the source tree";
      } else {
        schedule_file_ = found.front();
      }
    }
    if (!schedule_file_.empty()) {
      try {
        designed_ = LoadGainSchedule(schedule_file_);
      } catch (const ConfigError& e) {
        throw ConfigError(std::string("designed schedule: ") + e.what());
      }
    }
  }
  if (options_.guarantees && options_.design && options_.designed_schedule.empty()) {
    const std::vector<std::string> found =
        FindUnderRoots(options_.search_roots, {kDefaultConstrainedSchedule});
    if (!found.empty()) {
      constrained_file_ = found.front();
      try {
        constrained_ = LoadGainSchedule(constrained_file_);
      } catch (const ConfigError& e) {
        throw ConfigError(std::string("constrained schedule: ") + e.what());
      }
    }
  }
  condition_files_ = options_.condition_files;
  if (options_.conditions && condition_files_.empty()) {
    condition_files_ = FindExamples(options_.search_roots, RealConditionsExampleNames());
  }
  if (options_.wind)
    wind_files_ = FindExamples(options_.search_roots, WindComparisonExampleNames());
  for (const std::string& file : condition_files_) LoadScenario(file);
  for (const std::string& file : wind_files_) LoadScenario(file);
}

void ReproductionJob::Progress(const std::string& message) const {
  if (options_.progress) options_.progress(message);
}

ReproductionJobResult ReproductionJob::Run(const std::string& directory) const {
  ReproductionOptions run;
  run.cases = options_.cases;
  run.jobs = options_.jobs;
  run.progress = options_.progress;
  ReproductionJobResult result;
  result.cases = RunReproduction(run);
  ReportOptions report;
  report.figures = options_.figures;
  report.jobs = options_.jobs;
  report.progress = options_.progress;
  AddDesignSection(result.cases, directory, &report);
  AddBeyondPaperSections(result.cases, directory, &report);
  result.files = WriteReproductionReport(result.cases, directory, report);
  for (const ReportSection& section : report.sections) {
    for (const ReportFigure& figure : section.figures) {
      std::error_code ec;
      if (std::filesystem::exists(std::filesystem::path(directory) / figure.path, ec)) {
        ++result.section_figures;
      }
    }
  }
  return result;
}

void ReproductionJob::AddDesignSection(const std::vector<ReproductionCase>& cases,
                                       const std::string& directory, ReportOptions* report) const {
  if (!options_.design) return;
  if (!designed_) {
    report->sections.push_back(SkippedScheduleComparisonSection(design_skipped_));
    Progress("design section skipped: " + design_skipped_);
    return;
  }
  Progress("design section: flying " + schedule_file_ + " on " + std::to_string(cases.size()) +
           " cases");
  ScheduleComparisonOptions compare;
  compare.jobs = options_.jobs;
  const ScheduleComparison comparison = CompareSchedules(cases, designed_, schedule_file_, compare);
  report->sections.push_back(ScheduleComparisonSection(comparison, directory, options_.figures));
  Progress(StrFormat(
      "design section: summed IAE %.4f (Table 2) -> %.4f (designed), %.1f %% lower; over %g-%g "
      "kg designed %s with margin %.4f 1/s, Table 2 %s",
      comparison.reference_total_iae, comparison.designed_total_iae,
      100.0 * comparison.iae_reduction, compare.mass_min, compare.mass_max,
      Verdict(comparison.designed_stability).c_str(), -comparison.designed_stability.max_abscissa,
      Verdict(comparison.reference_stability).c_str()));
}

void ReproductionJob::AddBeyondPaperSections(const std::vector<ReproductionCase>& cases,
                                             const std::string& directory,
                                             ReportOptions* report) const {
  if (options_.guarantees) {
    std::vector<NamedSchedule> designed;
    std::string names = "Table 2";
    for (const auto& [file, schedule] :
         {std::pair(schedule_file_, designed_), std::pair(constrained_file_, constrained_)}) {
      if (!schedule) continue;
      designed.push_back({std::filesystem::path(file).filename().string(), schedule});
      names += ", " + file;
    }
    Progress("guarantees section: certifying " + names);
    const Guarantees guarantees = ComputeGuarantees(cases, designed);
    report->sections.push_back(GuaranteesSection(guarantees, directory, options_.figures));
  }
  if (!condition_files_.empty()) {
    const std::vector<RealConditionsFlight> flights =
        RunRealConditions(condition_files_, options_.jobs, options_.progress);
    report->sections.push_back(RealConditionsSection(flights, directory, options_.figures));
  } else if (options_.conditions) {
    const std::string why =
        "the example scenarios (examples/scenarios/) were found neither in the working "
        "directory nor in the source tree; pass them with --conditions FILE...";
    report->sections.push_back(SkippedRealConditionsSection(why));
    Progress("real-conditions section skipped: " + why);
  }
  if (!wind_files_.empty()) {
    const std::vector<WindComparisonFlight> flights =
        RunWindComparison(wind_files_, options_.jobs, options_.progress);
    report->sections.push_back(WindComparisonSection(flights, directory, options_.figures));
  } else if (options_.wind) {
    const std::string why =
        "the wind scenarios (examples/scenarios/) were found neither in the working directory "
        "nor in the source tree";
    report->sections.push_back(SkippedWindComparisonSection(why));
    Progress("wind section skipped: " + why);
  }
}

}  // namespace slung
