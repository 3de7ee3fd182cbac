#include "analysis/gnuplot.h"

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>

#include "common/atomic_file.h"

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

// A private directory removed on destruction.
class TemporaryDirectory {
 public:
  TemporaryDirectory() {
    std::string pattern = (fs::temp_directory_path() / "slung_plot_XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) {
      throw GnuplotError("cannot create a temporary directory for gnuplot in " +
                         fs::temp_directory_path().string());
    }
    path_ = pattern;
  }
  ~TemporaryDirectory() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TemporaryDirectory(const TemporaryDirectory&) = delete;
  TemporaryDirectory& operator=(const TemporaryDirectory&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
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
  s += "set key top right opaque samplen 3 spacing 1.2\n";
  s += "set style data lines\n";
  s += "set multiplot layout " + std::to_string(rows) + "," + std::to_string(columns);
  if (!options.title.empty()) s += " title " + GnuplotQuote(options.title);
  s += "\n";
  int block = 0;
  for (const Figure& f : panels) {
    s += "set title " + GnuplotQuote(f.title) + "\n";
    s += "set xlabel " + GnuplotQuote(f.xlabel) + "\n";
    s += "set ylabel " + GnuplotQuote(f.ylabel) + "\n";
    s += "plot ";
    for (size_t i = 0; i < f.series.size(); ++i) {
      if (i > 0) s += ", \\\n     ";
      s += GnuplotQuote(data_path) + " index " + std::to_string(block++) +
           " using 1:2 with lines linewidth 2 title " + GnuplotQuote(f.series[i].label);
    }
    s += "\n";
  }
  s += "unset multiplot\n";
  s += "set output\n";
  return s;
}

void RenderPng(const std::vector<Figure>& panels, const std::string& path,
               const PngOptions& options) {
  Validate(panels, options);
  TemporaryDirectory dir;
  const std::string data_path = (dir.path() / "data.dat").string();
  const std::string script_path = (dir.path() / "plot.gp").string();
  const std::string png_path = (dir.path() / "plot.png").string();
  const std::string log_path = (dir.path() / "gnuplot.log").string();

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
  WriteFileAtomically(data_path, data);
  WriteFileAtomically(
      script_path, MakeGnuplotScript(panels, data_path, png_path, options, GnuplotPngTerminal()));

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
  if (!fs::exists(png_path, ec) || fs::file_size(png_path, ec) == 0) {
    throw GnuplotError("gnuplot produced no image for '" + path + "': " + log);
  }
  WriteFileAtomically(path, ReadFile(png_path));
}

void RenderPng(const Figure& figure, const std::string& path, const PngOptions& options) {
  RenderPng(std::vector<Figure>{figure}, path, options);
}

}  // namespace slung
