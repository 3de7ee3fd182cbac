#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace slung {

/// One curve of a plot.
struct PlotSeries {
  std::string label;  ///< legend entry
  std::vector<double> x;
  std::vector<double> y;  ///< same length as x; NaN leaves a gap
};

/// One panel: axes with labels (put the units in them, e.g. "position error [m]") and curves.
struct Figure {
  std::string title;
  std::string xlabel;
  std::string ylabel;
  std::vector<PlotSeries> series;
};

/// Size and layout of a PNG.
struct PngOptions {
  int width = 1000;        ///< pixels
  int panel_height = 340;  ///< pixels per row of panels
  int columns = 1;         ///< panels per row; rows = ceil(panels / columns)
  std::string title;       ///< title over all panels (multi-panel figures)
  std::string font = "Sans,10";
};

/// gnuplot failed (non-zero exit status or no output); what() includes its messages.
class GnuplotError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The gnuplot binary: $SLUNG_GNUPLOT if set, else "gnuplot" (searched in PATH).
std::string GnuplotExecutable();

/// True if GnuplotExecutable() runs; callers skip figures (with a note) otherwise.
bool IsGnuplotAvailable();

/// "pngcairo" if this gnuplot has it (anti-aliased, UTF-8 labels), else "png".
std::string GnuplotPngTerminal();

/// The gnuplot script that draws `panels` from `data_path` (one data block per series, in
/// panel order, as written by RenderPng) into `png_path`. Exposed for tests.
std::string MakeGnuplotScript(const std::vector<Figure>& panels, const std::string& data_path,
                              const std::string& png_path, const PngOptions& options,
                              const std::string& terminal);

/// Renders the panels (stacked in options.columns columns) into one PNG at `path`: data and
/// script go to a private temporary directory, gnuplot renders there, and the PNG is then
/// written atomically to `path`. Throws std::invalid_argument for an empty figure, a series
/// with mismatched or no points; GnuplotError if gnuplot fails; FileError if `path` cannot be
/// written.
void RenderPng(const std::vector<Figure>& panels, const std::string& path,
               const PngOptions& options = {});
void RenderPng(const Figure& figure, const std::string& path, const PngOptions& options = {});

}  // namespace slung
