#include "analysis/gnuplot.h"

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <system_error>

#include "common/atomic_file.h"
#include "common/temporary_registry.h"

namespace slung {
namespace {

namespace fs = std::filesystem;

// Quotes `s` for /bin/sh.
std::string ShellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

// A gnuplot single-quoted string: no escapes are interpreted except '' for a quote.
std::string GnuplotQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') out += '\'';
    if (c != '\n') out += c;
  }
  return out + "'";
}

// Exit status of a shell command, or -1 if it did not exit normally.
int Run(const std::string& command) {
  const int status = std::system(command.c_str());
  if (status == -1 || !WIFEXITED(status)) return -1;
  return WEXITSTATUS(status);
}

// A private directory removed on destruction or on SIGINT/SIGTERM; its name carries the PID,
// so one left by a killed process is removed by the next process that renders.
class TemporaryDirectory {
 public:
  TemporaryDirectory() {
    static std::once_flag stale_swept;
    std::call_once(stale_swept, [] { RemoveStaleTemporaries(fs::temp_directory_path()); });
    std::string pattern =
        (fs::temp_directory_path() / ("slung_plot_" + TemporaryPidTag() + "_XXXXXX")).string();
    if (::mkdtemp(pattern.data()) == nullptr) {
      throw GnuplotError("cannot create a temporary directory for gnuplot in " +
                         fs::temp_directory_path().string());
    }
    path_ = pattern;
    registration_.emplace(pattern);
  }
  ~TemporaryDirectory() {
    std::error_code ec;
    fs::remove_all(path_, ec);
    registration_.reset();
  }
  TemporaryDirectory(const TemporaryDirectory&) = delete;
  TemporaryDirectory& operator=(const TemporaryDirectory&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
  std::optional<TemporaryRegistration> registration_;
};

void AppendNumber(double v, std::string* out) {
  if (!std::isfinite(v)) {
    *out += "NaN";
    return;
  }
  char buffer[40];
  const int n = std::snprintf(buffer, sizeof(buffer), "%.10g", v);
  out->append(buffer, static_cast<size_t>(n));
}

// The 1-2-5 × 10^k step that puts at most about `count` ticks on the x range of `f`; 0 if
// the range is empty.
double XticStep(const Figure& f, int count) {
  double lo = 1e300, hi = -1e300;
  for (const PlotSeries& s : f.series) {
    for (double x : s.x) {
      if (!std::isfinite(x)) continue;
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
  }
  if (!(hi > lo)) return 0.0;
  const double raw = (hi - lo) / count;
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * decade >= raw) return m * decade;
  }
  return 10.0 * decade;
}

void Validate(const std::vector<Figure>& panels, const PngOptions& options) {
  if (panels.empty()) throw std::invalid_argument("RenderPng: no panels");
  if (options.width < 100 || options.panel_height < 100 || options.columns < 1) {
    throw std::invalid_argument(
        "RenderPng: width and panel height must be >= 100 px, columns >= 1");
  }
  for (const Figure& f : panels) {
    if (f.series.empty()) {
      throw std::invalid_argument("RenderPng: panel '" + f.title + "' has no series");
    }
    for (const PlotSeries& s : f.series) {
      if (s.line_type < 0) {
        throw std::invalid_argument("RenderPng: series '" + s.label + "' of panel '" + f.title +
                                    "' has line type " + std::to_string(s.line_type) +
                                    ", expected 0 (by position) or more");
      }
      if (s.x.size() != s.y.size() || s.x.empty()) {
        throw std::invalid_argument("RenderPng: series '" + s.label + "' of panel '" + f.title +
                                    "' has " + std::to_string(s.x.size()) + " x and " +
                                    std::to_string(s.y.size()) + " y values");
      }
    }
  }
}

}  // namespace

std::string GnuplotExecutable() {
  const char* env = std::getenv("SLUNG_GNUPLOT");
  return env != nullptr && *env != '\0' ? std::string(env) : std::string("gnuplot");
}

bool IsGnuplotAvailable() {
  return Run(ShellQuote(GnuplotExecutable()) + " --version >/dev/null 2>&1") == 0;
}

std::string GnuplotPngTerminal() {
  const int rc =
      Run(ShellQuote(GnuplotExecutable()) + " -e 'set terminal pngcairo' >/dev/null 2>&1");
  return rc == 0 ? "pngcairo" : "png";
}

std::string MakeGnuplotScript(const std::vector<Figure>& panels, const std::string& data_path,
                              const std::string& png_path, const PngOptions& options,
                              const std::string& terminal) {
  const int columns = std::min<int>(options.columns, static_cast<int>(panels.size()));
  const int rows = (static_cast<int>(panels.size()) + columns - 1) / columns;
  const int title_space = options.title.empty() ? 0 : 30;
  std::string s;
  s += "set terminal " + terminal + " size " + std::to_string(options.width) + "," +
       std::to_string(rows * options.panel_height + title_space) + " font " +
       GnuplotQuote(options.font) + " noenhanced\n";
  s += "set output " + GnuplotQuote(png_path) + "\n";
  s += "set datafile missing 'NaN'\n";
  s += "set grid\n";
  switch (options.legend) {
    case LegendPlacement::kBelow:
      s += "set key below horizontal samplen 3 spacing 1.2\n";
      break;
    case LegendPlacement::kOutsideRight:
      s += "set key outside right top vertical samplen 3 spacing 1.2\n";
      break;
    case LegendPlacement::kInside:
      s += "set key top right opaque samplen 3 spacing 1.2\n";
      break;
  }
  s += "set style data lines\n";
  // 5 % headroom above and below the data, so a constant curve is not hidden on the border.
  s += "set offsets graph 0, graph 0, graph 0.05, graph 0.05\n";
  s += "set multiplot layout " + std::to_string(rows) + "," + std::to_string(columns);
  if (!options.title.empty()) s += " title " + GnuplotQuote(options.title);
  s += "\n";
  int block = 0;
  bool y_min_set = false;  // a panel fixed the y axis's start: later ones autoscale again
  for (const Figure& f : panels) {
    s += "set title " + GnuplotQuote(f.title) + "\n";
    s += "set xlabel " + GnuplotQuote(f.xlabel) + "\n";
    s += "set ylabel " + GnuplotQuote(f.ylabel) + "\n";
    if (options.max_xtics > 0) {
      const double step = XticStep(f, options.max_xtics);
      if (step > 0.0) {
        char line[64];
        std::snprintf(line, sizeof(line), "set xtics %.6g\n", step);
        s += line;
      } else {
        s += "set xtics autofreq\n";
      }
    }
    if (std::isfinite(f.y_min)) {
      char line[64];
      std::snprintf(line, sizeof(line), "set yrange [%.9g:*]\n", f.y_min);
      s += line;
      s += "set offsets graph 0, graph 0, graph 0.05, 0\n";  // gnuplot extends a fixed end too
      y_min_set = true;
    } else if (y_min_set) {
      s += "set yrange [*:*]\n";
      s += "set offsets graph 0, graph 0, graph 0.05, graph 0.05\n";
      y_min_set = false;
    }
    for (size_t i = 0; i < f.shaded.size(); ++i) {
      char line[200];
      std::snprintf(line, sizeof(line),
                    "set object %zu rect from first %.9g, graph 0 to first %.9g, graph 1 behind "
                    "fillcolor rgb '#d9d9d9' fillstyle solid 1.0 noborder\n",
                    i + 1, f.shaded[i].first, f.shaded[i].second);
      s += line;
    }
    s += "plot ";
    for (size_t i = 0; i < f.series.size(); ++i) {
      if (i > 0) s += ", \\\n     ";
      s += GnuplotQuote(data_path) + " index " + std::to_string(block++) +
           " using 1:2 with lines " +
           (f.series[i].line_type > 0 ? "linetype " + std::to_string(f.series[i].line_type) + " "
                                      : std::string()) +
           "linewidth 2 " +
           (f.series.size() == 1 ? std::string("notitle")
                                 : "title " + GnuplotQuote(f.series[i].label));
    }
    s += "\n";
    if (!f.shaded.empty()) s += "unset object\n";
  }
  s += "unset multiplot\n";
  s += "set output\n";
  return s;
}

namespace {

// Runs the script `make_script(data_path, image_path)` over `data` in a private temporary
// directory and writes the image to `path` atomically.
template <typename MakeScript>
void RenderWithGnuplot(const std::string& data, MakeScript make_script, const std::string& path) {
  TemporaryDirectory dir;
  const std::string data_path = (dir.path() / "data.dat").string();
  const std::string script_path = (dir.path() / "plot.gp").string();
  const std::string image_path = (dir.path() / "plot.img").string();
  const std::string log_path = (dir.path() / "gnuplot.log").string();
  WriteFileAtomically(data_path, data);
  WriteFileAtomically(script_path, make_script(data_path, image_path));
  const int rc = Run(ShellQuote(GnuplotExecutable()) + " " + ShellQuote(script_path) + " >" +
                     ShellQuote(log_path) + " 2>&1");
  std::string log;
  try {
    log = ReadFile(log_path);
  } catch (const FileError&) {
    // No log: the shell could not even start gnuplot; the exit status says enough.
  }
  if (rc != 0) {
    throw GnuplotError("gnuplot failed (exit status " + std::to_string(rc) + ") rendering '" +
                       path + "': " + log);
  }
  std::error_code ec;
  if (!fs::exists(image_path, ec) || fs::file_size(image_path, ec) == 0) {
    throw GnuplotError("gnuplot produced no image for '" + path + "': " + log);
  }
  WriteFileAtomically(path, ReadFile(image_path));
}

}  // namespace

void RenderPng(const std::vector<Figure>& panels, const std::string& path,
               const PngOptions& options) {
  Validate(panels, options);
  // gnuplot's "index" counts blocks separated by two blank lines.
  std::string data;
  for (const Figure& f : panels) {
    for (const PlotSeries& series : f.series) {
      data += "# " + series.label + "\n";
      for (size_t k = 0; k < series.x.size(); ++k) {
        AppendNumber(series.x[k], &data);
        data += ' ';
        AppendNumber(series.y[k], &data);
        data += '\n';
      }
      data += "\n\n";
    }
  }
  const std::string terminal = GnuplotPngTerminal();
  RenderWithGnuplot(
      data,
      [&](const std::string& data_path, const std::string& image_path) {
        return MakeGnuplotScript(panels, data_path, image_path, options, terminal);
      },
      path);
}

void RenderPng(const Figure& figure, const std::string& path, const PngOptions& options) {
  RenderPng(std::vector<Figure>{figure}, path, options);
}

}  // namespace slung

namespace slung {
namespace {

void ValidatePath(const PathSeries& p, size_t n, const char* what) {
  if (p.x.empty() || p.x.size() != p.y.size() || p.x.size() != p.z.size() ||
      (n > 0 && p.x.size() != n)) {
    throw std::invalid_argument(std::string(what) + ": path '" + p.label + "' has " +
                                std::to_string(p.x.size()) + " x, " + std::to_string(p.y.size()) +
                                " y and " + std::to_string(p.z.size()) + " z values");
  }
}

void AppendPath(const PathSeries& p, std::string* data) {
  *data += "# " + p.label + "\n";
  for (size_t k = 0; k < p.x.size(); ++k) {
    AppendNumber(p.x[k], data);
    *data += ' ';
    AppendNumber(p.y[k], data);
    *data += ' ';
    AppendNumber(p.z[k], data);
    *data += '\n';
  }
  *data += "\n\n";
}

// Fixed axis ranges around every point of `paths`, with a margin.
std::string RangesOf(const std::vector<const PathSeries*>& paths) {
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (const PathSeries* p : paths) {
    const std::vector<double>* axes[3] = {&p->x, &p->y, &p->z};
    for (int a = 0; a < 3; ++a) {
      for (double v : *axes[a]) {
        if (!std::isfinite(v)) continue;
        lo[a] = std::min(lo[a], v);
        hi[a] = std::max(hi[a], v);
      }
    }
  }
  std::string s;
  const char* names[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    if (lo[a] > hi[a]) lo[a] = hi[a] = 0.0;
    const double margin = std::max(0.1, 0.05 * (hi[a] - lo[a]));
    char line[128];
    std::snprintf(line, sizeof(line), "set %srange [%.6g:%.6g]\n", names[a], lo[a] - margin,
                  hi[a] + margin);
    s += line;
  }
  return s;
}

// The samples a frame is drawn at: the first, one every frame_period, and the last.
std::vector<size_t> FrameSamples(const CableAnimation& a) {
  std::vector<size_t> frames;
  double next = a.t.empty() ? 0.0 : a.t.front();
  for (size_t k = 0; k < a.t.size(); ++k) {
    if (a.t[k] + 1e-9 < next && k + 1 != a.t.size()) continue;
    next += a.frame_period;
    frames.push_back(k);
  }
  return frames;
}

std::string Axes3d() {
  return "set xlabel 'x [m]'\nset ylabel 'y [m]'\nset zlabel 'z [m]' rotate parallel\n"
         "set view 60,35,1.15\nset view equal xy\nset xyplane relative 0\nset grid\n"
         "set key below horizontal samplen 3\n";
}

}  // namespace

void RenderPath3dPng(const std::string& title, const std::vector<PathSeries>& paths,
                     const std::string& path, const PngOptions& options) {
  if (paths.empty()) throw std::invalid_argument("RenderPath3dPng: no paths");
  std::vector<const PathSeries*> all;
  std::string data;
  for (const PathSeries& p : paths) {
    ValidatePath(p, 0, "RenderPath3dPng");
    all.push_back(&p);
    AppendPath(p, &data);
  }
  const std::string terminal = GnuplotPngTerminal();
  RenderWithGnuplot(
      data,
      [&](const std::string& data_path, const std::string& image_path) {
        std::string s = "set terminal " + terminal + " size " + std::to_string(options.width) +
                        "," + std::to_string(options.panel_height) + " font " +
                        GnuplotQuote(options.font) + " noenhanced\n";
        s += "set output " + GnuplotQuote(image_path) + "\n";
        s += "set title " + GnuplotQuote(title) + "\n" + Axes3d() + RangesOf(all);
        s += "splot ";
        for (size_t i = 0; i < paths.size(); ++i) {
          if (i > 0) s += ", \\\n      ";
          s += GnuplotQuote(data_path) + " index " + std::to_string(i) +
               " using 1:2:3 with lines linewidth 2 title " + GnuplotQuote(paths[i].label);
        }
        return s + "\nset output\n";
      },
      path);
}

std::string MakeCableAnimationScript(const CableAnimation& a, const std::string& data_path,
                                     const std::string& gif_path) {
  std::vector<const PathSeries*> all = {&a.vehicle, &a.payload};
  const bool reference = !a.reference.x.empty();
  if (reference) all.push_back(&a.reference);
  std::string s = "set terminal gif animate delay " + std::to_string(a.frame_delay) + " size " +
                  std::to_string(a.width) + "," + std::to_string(a.height) + " noenhanced\n";
  s += "set output " + GnuplotQuote(gif_path) + "\n" + Axes3d() + RangesOf(all);
  const std::string data = GnuplotQuote(data_path);
  // Blocks: 0 vehicle, 1 payload, 2 reference (if any), then one two-point cable per frame.
  const int first_frame_block = reference ? 3 : 2;
  int frame = 0;
  for (const size_t k : FrameSamples(a)) {
    const std::string upto = " every ::0::" + std::to_string(k);
    char title[160];
    std::snprintf(title, sizeof(title), "%s   t = %.2f s", a.title.c_str(), a.t[k]);
    s += "set title " + GnuplotQuote(title) + "\n";
    s += "splot ";
    if (reference) {
      s += data +
           " index 2 using 1:2:3 with lines dashtype 2 linewidth 1 linecolor rgb "
           "'#888888' title 'reference', \\\n      ";
    }
    s += data + " index 0" + upto +
         " using 1:2:3 with lines linewidth 2 linecolor rgb '#1f77b4' title 'vehicle', \\\n"
         "      " +
         data + " index 1" + upto +
         " using 1:2:3 with lines linewidth 2 linecolor rgb '#d62728' title 'payload', \\\n"
         "      " +
         data + " index " + std::to_string(first_frame_block + frame) +
         " using 1:2:3 with linespoints linewidth 2 pointtype 7 pointsize 1.5 linecolor rgb "
         "'black' title 'cable'\n";
    ++frame;
  }
  return s + "set output\n";
}

void RenderCableAnimationGif(const CableAnimation& a, const std::string& path) {
  const size_t n = a.t.size();
  if (n == 0) throw std::invalid_argument("RenderCableAnimationGif: no samples");
  ValidatePath(a.vehicle, n, "RenderCableAnimationGif");
  ValidatePath(a.payload, n, "RenderCableAnimationGif");
  if (!a.reference.x.empty()) ValidatePath(a.reference, 0, "RenderCableAnimationGif");
  if (!(a.frame_period > 0.0) || a.frame_delay < 1 || a.width < 100 || a.height < 100) {
    throw std::invalid_argument(
        "RenderCableAnimationGif: need a positive frame period and delay, >= 100 px");
  }
  std::string data;
  AppendPath(a.vehicle, &data);
  AppendPath(a.payload, &data);
  if (!a.reference.x.empty()) AppendPath(a.reference, &data);
  for (const size_t k : FrameSamples(a)) {
    AppendPath({"cable",
                {a.vehicle.x[k], a.payload.x[k]},
                {a.vehicle.y[k], a.payload.y[k]},
                {a.vehicle.z[k], a.payload.z[k]}},
               &data);
  }
  RenderWithGnuplot(
      data,
      [&](const std::string& data_path, const std::string& image_path) {
        return MakeCableAnimationScript(a, data_path, image_path);
      },
      path);
}

}  // namespace slung
