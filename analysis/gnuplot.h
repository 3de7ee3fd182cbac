#pragma once

#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace slung {

/// One curve of a plot.
struct PlotSeries {
  std::string label;  ///< legend entry
  std::vector<double> x;
  std::vector<double> y;  ///< same length as x; NaN leaves a gap
  /// gnuplot's line type (its colour): give one flight the same in every panel it is in.
  /// 0: the curve's position in its panel (1 for the first).
  int line_type = 0;
};

/// One panel: axes with labels (put the units in them, e.g. "position error [m]") and curves.
struct Figure {
  std::string title;
  std::string xlabel;
  std::string ylabel;
  std::vector<PlotSeries> series;
  /// x intervals [from, to] shaded grey behind the curves (e.g. a slack cable's intervals).
  std::vector<std::pair<double, double>> shaded = {};
  /// Finite: the y axis starts here (0 for a magnitude or an angle that cannot be negative),
  /// without the headroom below the data; NaN: autoscaled.
  double y_min = std::numeric_limits<double>::quiet_NaN();
};

/// Where a panel's legend goes. A panel with one curve never has one (its title and axis
/// labels say what it is).
enum class LegendPlacement {
  kBelow,         ///< under the axes, entries side by side: never covers data
  kOutsideRight,  ///< right of the axes, entries stacked: never covers data
  kInside,        ///< top right inside the axes (only for plots known to leave it empty)
};

/// Size and layout of a PNG.
struct PngOptions {
  int width = 1000;        ///< pixels
  int panel_height = 340;  ///< pixels per row of panels
  int columns = 1;         ///< panels per row; rows = ceil(panels / columns)
  std::string title;       ///< title over all panels (multi-panel figures)
  std::string font = "Sans,10";
  LegendPlacement legend = LegendPlacement::kBelow;
  /// > 0: at most about this many x tick labels per panel, at a 1-2-5 step (for long labels
  /// such as 0.00025 in narrow panels, which gnuplot's automatic ticks run together).
  int max_xtics = 0;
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

/// A curve in space (m), for RenderPath3dPng and CableAnimation.
struct PathSeries {
  std::string label;
  std::vector<double> x, y, z;  ///< same length
};

/// The paths in one 3-D axes, x and y to the same scale (x, y, z in m, z up), legend below: where a
/// vehicle and its payload flew. `options.panel_height` is the image height. Throws like
/// RenderPng.
void RenderPath3dPng(const std::string& title, const std::vector<PathSeries>& paths,
                     const std::string& path, const PngOptions& options = {});

/// A vehicle on a cable above its payload, for RenderCableAnimationGif.
struct CableAnimation {
  std::string title;
  std::vector<double> t;       ///< s, one per sample of `vehicle` and `payload`
  PathSeries vehicle;          ///< quadrotor position at t
  PathSeries payload;          ///< payload position at t
  PathSeries reference;        ///< optional (no points: not drawn), the path asked for
  double frame_period = 0.25;  ///< s of flight between frames
  int frame_delay = 5;         ///< display time of a frame, 1/100 s (5: 5× real time at 0.25 s)
  int width = 640;             ///< pixels
  int height = 480;            ///< pixels
};

/// The script of RenderCableAnimationGif over `data_path` (written by it); exposed for tests.
std::string MakeCableAnimationScript(const CableAnimation& animation, const std::string& data_path,
                                     const std::string& gif_path);

/// An animated GIF (gnuplot's `gif animate` terminal): frame by frame, the cable from vehicle
/// to payload at that time, both ends as dots and the paths flown so far, in fixed axes with
/// x and y to the same scale. Throws std::invalid_argument for mismatched or empty samples,
/// GnuplotError if gnuplot fails, FileError if `path` cannot be written.
void RenderCableAnimationGif(const CableAnimation& animation, const std::string& path);

}  // namespace slung
