#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "analysis/metrics.h"
#include "closed_loop/scenario_runner.h"
#include "config/scenario.h"
#include "systems/framework/time_series.h"

namespace slung {

/// One column of the paper's Table 3: a trajectory of Sec. IV with one payload mass.
struct PaperCase {
  std::string name;                   ///< command-line name, e.g. "p2p-0.5"
  std::string title;                  ///< e.g. "point to point (Sec. IV-A), 0.5 kg"
  bool helix = false;                 ///< Sec. IV-B (p̈_d ≠ 0) rather than IV-A (p̈_d = 0)
  double payload_mass = 0.0;          ///< kg
  std::array<double, 5> paper_eta{};  ///< Table 3: η_x, η_y, η_z, η_α, η_β
  std::string paper_figure;           ///< "Fig. 3" … "Fig. 6"
};

/// The four cases of Table 3 in the paper's column order: p2p-0.5, p2p-1, helix-0.5, helix-1.
const std::vector<PaperCase>& PaperCases();

/// The names of PaperCases(), comma-separated (for messages).
std::string PaperCaseNames();

/// The scenario of `paper_case` flown with `controller`: every value the
/// default of Scenario (the paper's where it gives one, docs/scenarios.md) except payload,
/// trajectory and initial position; identical to examples/scenarios/paper-*.yaml with
/// controller.type set (tested).
Scenario MakePaperScenario(const PaperCase& paper_case, ControllerType controller);

/// One flight of the reproduction.
struct ReproductionFlight {
  Scenario scenario;
  FlightResult result;  ///< result.log: the trajectory.csv channels
  /// Extra channels at the log times: "attitude_error" (angle of R_dᵀR, rad) and "x_c", "y_c",
  /// "z_c" (the reference the position controller follows: the shaped one for the SMC).
  TimeSeries extra;
  RunMetrics metrics;
  double peak_tilt = 0.0;  ///< max angle between body z and e_3, rad
};

/// Both controllers on one case, and the IAE ratios η = IAE(var-param)/IAE(SMC) (eq. 95).
struct ReproductionCase {
  PaperCase paper;
  ReproductionFlight var_param;
  ReproductionFlight smc;
  IaeRatios eta;
};

struct ReproductionOptions {
  /// Case names (PaperCase::name) to run, in this order; empty: all four.
  std::vector<std::string> cases;
  /// Flights run in parallel; 0: std::thread::hardware_concurrency(). Results do not depend
  /// on it (each flight is independent and deterministic).
  int jobs = 0;
  /// Called (from any thread, serialised) as each flight finishes, with a one-line message.
  std::function<void(const std::string&)> progress;
};

/// Runs every selected case with both controllers. Throws std::invalid_argument naming the
/// valid cases for an unknown case name, SimulationError for a failed flight.
std::vector<ReproductionCase> RunReproduction(const ReproductionOptions& options);

/// table3.csv: one row per cell (channel × case) with the measured and the paper's η and
/// whether they are on the same side of 1. Deterministic text (fixed formatting).
std::string FormatTable3Csv(const std::vector<ReproductionCase>& cases);

/// A PNG of a ReportSection, already written under the report directory.
struct ReportFigure {
  std::string path;     ///< relative to the report directory, e.g. "figures/design-gains.png"
  std::string caption;  ///< Markdown inline text
};

/// An extra section appended to the report by code outside this file (e.g. the design
/// comparison of reports/schedule_comparison.h, assembled by `slung reproduce`). It comes after
/// the paper's figures and before "Parameters", as a level-2 heading `title`, then `markdown`,
/// then `figures` in order (embedded as base64 in the HTML; a missing file is stated, not
/// fatal). report.md gets `markdown` verbatim; report.html renders this subset of it: blank-line
/// separated paragraphs, "###"/"####" headings, "- " bullet lists, pipe tables (header row,
/// separator row, body rows) and the inline **bold**, *italic*, `code`, [text](url).
struct ReportSection {
  std::string title;
  std::string markdown;
  std::vector<ReportFigure> figures;
};

struct ReportOptions {
  /// Render PNG figures with gnuplot (skipped, with a note in the report, if gnuplot is not
  /// available or fails).
  bool figures = true;
  int jobs = 0;  ///< parallel gnuplot renders; 0: hardware concurrency
  std::function<void(const std::string&)> progress;
  /// Extra sections, in this order (see ReportSection).
  std::vector<ReportSection> sections;
};

/// What WriteReproductionReport wrote.
struct ReportFiles {
  std::string markdown;              ///< DIR/report.md
  std::string html;                  ///< DIR/report.html (figures embedded as base64)
  std::string table3;                ///< DIR/table3.csv
  std::vector<std::string> figures;  ///< DIR/figures/*.png actually written
  std::vector<std::string> runs;     ///< DIR/runs/<case>-<controller>.csv
  bool figures_skipped = false;
  std::string figures_note;  ///< why figures were skipped (empty if rendered)
};

/// Writes table3.csv, the flights' CSV logs, the figures (paper Figs. 3–6: position and swing;
/// position and attitude error; mass estimate) and report.md / report.html into `directory`
/// (which must exist). Throws FileError if a file cannot be written.
ReportFiles WriteReproductionReport(const std::vector<ReproductionCase>& cases,
                                    const std::string& directory, const ReportOptions& options);

}  // namespace slung
