#pragma once

#include <functional>
#include <string>
#include <vector>

#include "reports/report_builder.h"
#include "reports/reproduction.h"

namespace slung {

/// How WriteReproductionReport renders.
struct ReportOptions {
  /// Render PNG figures with gnuplot (skipped, with a note in the report, if gnuplot is not
  /// available or fails).
  bool figures = true;
  int jobs = 0;  ///< parallel gnuplot renders; 0: hardware concurrency
  std::function<void(const std::string&)> progress;
  /// Sections made elsewhere (e.g. the design comparison of reports/schedule_comparison.h,
  /// assembled by `slung reproduce`), in this order after the paper's figures and before
  /// "Parameters" (see ReportSection).
  std::vector<ReportSection> sections;
};

/// What WriteReproductionReport wrote.
struct ReportFiles {
  std::string markdown;              ///< DIR/report.md
  std::string html;                  ///< DIR/report.html (figures embedded as base64)
  std::string table3;                ///< DIR/table3.csv
  std::vector<std::string> figures;  ///< DIR/figures/*.png actually written
  /// DIR/figures/<case>-animation.gif: vehicle, cable and payload of each var-param flight
  std::vector<std::string> animations;
  std::vector<std::string> runs;  ///< DIR/runs/<case>-<controller>.csv
  bool figures_skipped = false;
  std::string figures_note;  ///< why figures were skipped (empty if rendered)
};

/// Writes table3.csv, the flights' CSV logs, the figures (paper Figs. 3–6: position and swing;
/// position and attitude error; mass estimate) and report.md / report.html into `directory`
/// (which must exist). Throws FileError if a file cannot be written.
ReportFiles WriteReproductionReport(const std::vector<ReproductionCase>& cases,
                                    const std::string& directory, const ReportOptions& options);

}  // namespace slung
