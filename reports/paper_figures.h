#pragma once

#include <functional>
#include <string>
#include <vector>

#include "analysis/gnuplot.h"
#include "reports/report_builder.h"
#include "reports/reproduction.h"

namespace slung {

/// One PNG of the reproduction (paper Figs. 3–6): its panels and where it goes.
struct PaperFigure {
  std::vector<Figure> panels;
  PngOptions options;
  std::string file;     ///< name under figures/, e.g. "p2p-0.5-a-position-swing.png"
  std::string caption;  ///< Markdown inline text
  int case_index = 0;   ///< index into the cases it was made from
};

/// Three figures per case, in case order: position and swing angles; position and attitude
/// errors; mass estimate, each comparing the two controllers.
std::vector<PaperFigure> MakePaperFigures(const std::vector<ReproductionCase>& cases);

/// What RenderPaperFigures did.
struct RenderedFigures {
  std::vector<std::string> files;  ///< DIR/figures/<file>, in figure order; empty if skipped
  bool skipped = false;
  std::string note;  ///< why they were skipped (empty if rendered)
};

/// Renders `figures` into DIRECTORY/figures/ with gnuplot, `jobs` at a time, unless
/// `requested` is false or gnuplot cannot be run (then skipped, with the reason). A gnuplot
/// failure skips every figure; FileError if figures/ cannot be created.
RenderedFigures RenderPaperFigures(const std::vector<PaperFigure>& figures,
                                   const std::string& directory, bool requested, int jobs,
                                   const std::function<void(const std::string&)>& progress);

/// The report's section "Figures (paper Figs. 3–6)": one level-3 heading per case, its three
/// figures embedded, or why there are none.
void AddPaperFiguresSection(const std::vector<ReproductionCase>& cases,
                            const std::vector<PaperFigure>& figures,
                            const RenderedFigures& rendered, ReportBuilder* report);

}  // namespace slung
