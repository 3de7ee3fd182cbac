#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "reports/reproduction.h"
#include "reports/reproduction_report.h"
#include "systems/controllers/gain_schedule.h"

namespace slung {

/// What a reproduction report contains: the options of `slung reproduce` and of the Python
/// `slung.reproduce(out=...)`, which both run a ReproductionJob.
struct ReproductionJobOptions {
  /// Case names (PaperCase::name), in this order; empty: all four.
  std::vector<std::string> cases;
  /// Flights and figure renders run in parallel; 0: one per CPU core. Results do not depend
  /// on it.
  int jobs = 0;
  bool figures = true;  ///< render the PNG figures with gnuplot
  /// The design section: `designed_schedule` compared with Table 2; an empty file name means
  /// examples/schedules/designed.yaml under a search root (the section says it was skipped if
  /// there is none).
  bool design = true;
  std::string designed_schedule;
  /// The guarantees section (what slung verify proves): Table 2, the design section's schedule
  /// and, when that is the default one, also examples/schedules/designed-constrained.yaml under
  /// a search root if there is one.
  bool guarantees = true;
  /// The real-conditions section: `condition_files`, or when empty the example scenarios
  /// (RealConditionsExampleNames()) under a search root.
  bool conditions = true;
  std::vector<std::string> condition_files;
  bool wind = true;  ///< the wind section (WindComparisonExampleNames() under a search root)
  /// Directories searched, in order, for examples/ when an input is not given.
  std::vector<std::string> search_roots = {"."};
  /// Called (serialised) with one-line messages: each flight, each section, skipped sections.
  std::function<void(const std::string&)> progress;
};

/// What ReproductionJob::Run wrote.
struct ReproductionJobResult {
  std::vector<ReproductionCase> cases;
  ReportFiles files;
  /// Figures of the sections after the paper's (design, guarantees, conditions, wind) written.
  size_t section_figures = 0;
};

/// The whole reproduction report of docs/report.md: the paper's cases, then the design,
/// guarantees, real-conditions and wind sections, written as report.md, report.html,
/// table3.csv, runs/ and figures/.
class ReproductionJob {
 public:
  /// Checks the options and reads every input file before anything is flown: throws
  /// std::invalid_argument for an unknown case or contradictory options (a designed schedule
  /// or condition files with their section left out), ConfigError naming the file and key for
  /// a bad schedule or scenario.
  explicit ReproductionJob(ReproductionJobOptions options);

  /// Flies everything and writes the report into `directory` (which must exist; the callers
  /// pass a StagedOutput's staging directory). Throws SimulationError if a paper flight fails
  /// (a failed condition or wind flight is reported in its section), FileError if a file
  /// cannot be written.
  ReproductionJobResult Run(const std::string& directory) const;

  /// The designed schedule's file ("" if none is flown).
  const std::string& designed_schedule_file() const { return schedule_file_; }
  /// The further schedule of the guarantees section ("" if none).
  const std::string& constrained_schedule_file() const { return constrained_file_; }

 private:
  void AddDesignSection(const std::vector<ReproductionCase>& cases, const std::string& directory,
                        ReportOptions* report) const;
  void AddBeyondPaperSections(const std::vector<ReproductionCase>& cases,
                              const std::string& directory, ReportOptions* report) const;
  void Progress(const std::string& message) const;

  ReproductionJobOptions options_;
  std::string schedule_file_;
  std::string design_skipped_;  ///< why the design section is skipped ("" if it is not)
  std::shared_ptr<const GainSchedule> designed_;
  std::string constrained_file_;  ///< the guarantees section's further schedule ("" if none)
  std::shared_ptr<const GainSchedule> constrained_;
  std::vector<std::string> condition_files_;
  std::vector<std::string> wind_files_;
};

}  // namespace slung
