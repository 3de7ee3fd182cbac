#include "analysis/flight_figures.h"

#include <cmath>
#include <filesystem>

#include "analysis/gnuplot.h"

namespace slung {
namespace {

constexpr double kDegrees = 180.0 / M_PI;

PlotSeries Channel(const TimeSeries& log, const std::string& column, const std::string& label,
                   double scale = 1.0) {
  const int c = log.ColumnIndex(column);
  PlotSeries s{label, log.times(), {}};
  s.y.reserve(log.times().size());
  for (int k = 0; k < log.size(); ++k) s.y.push_back(scale * log.value(k, c));
  return s;
}

PathSeries Path(const TimeSeries& log, const std::string& x, const std::string& y,
                const std::string& z, const std::string& label) {
  return {label, Channel(log, x, "").y, Channel(log, y, "").y, Channel(log, z, "").y};
}

std::vector<Figure> PositionFigure(const TimeSeries& log) {
  std::vector<Figure> panels;
  for (const char* axis : {"x", "y", "z"}) {
    const std::string a = axis;
    panels.push_back({a + ": vehicle and reference",
                      "t [s]",
                      a + " [m]",
                      {Channel(log, a, a), Channel(log, a + "_d", a + "_d (reference)")}});
  }
  return panels;
}

std::vector<Figure> SwingFigure(const TimeSeries& log) {
  return {{"swing angle alpha (about x)",
           "t [s]",
           "alpha [deg]",
           {Channel(log, "alpha", "alpha", kDegrees)}},
          {"swing angle beta (about y)",
           "t [s]",
           "beta [deg]",
           {Channel(log, "beta", "beta", kDegrees)}}};
}

std::vector<Figure> ForcesFigure(const TimeSeries& log) {
  return {{"collective thrust",
           "t [s]",
           "thrust [N]",
           {Channel(log, "thrust", "commanded"), Channel(log, "thrust_produced", "produced")}},
          {"cable tension", "t [s]", "tension [N]", {Channel(log, "tension", "tension")}}};
}

Figure MassFigure(const TimeSeries& log, const MassSteps& true_mass) {
  PlotSeries truth{"true mass", {}, {}};
  for (size_t i = 0; i < true_mass.size(); ++i) {
    const double end = i + 1 < true_mass.size() ? true_mass[i + 1].first : log.times().back();
    truth.x.insert(truth.x.end(), {true_mass[i].first, end});
    truth.y.insert(truth.y.end(), {true_mass[i].second, true_mass[i].second});
  }
  Figure f{"payload mass", "t [s]", "mass [kg]", {Channel(log, "m_hat", "estimate m_hat")}};
  if (!truth.x.empty()) f.series.push_back(truth);
  return f;
}

}  // namespace

std::vector<std::string> WriteFlightFigures(const TimeSeries& log, const MassSteps& true_mass,
                                            const std::string& name, const std::string& directory) {
  namespace fs = std::filesystem;
  const auto file = [&](const char* f) { return (fs::path(directory) / f).string(); };
  std::vector<std::string> written;
  PngOptions stacked;
  stacked.title = name;
  stacked.panel_height = 260;
  RenderPng(PositionFigure(log), file("position.png"), stacked);
  written.push_back(file("position.png"));
  RenderPng(SwingFigure(log), file("swing.png"), stacked);
  written.push_back(file("swing.png"));
  RenderPng(ForcesFigure(log), file("forces.png"), stacked);
  written.push_back(file("forces.png"));
  PngOptions single;
  single.title = name;
  RenderPng(std::vector<Figure>{MassFigure(log, true_mass)}, file("mass.png"), single);
  written.push_back(file("mass.png"));
  const PathSeries vehicle = Path(log, "x", "y", "z", "vehicle");
  const PathSeries payload = Path(log, "xl", "yl", "zl", "payload");
  const PathSeries reference = Path(log, "x_d", "y_d", "z_d", "reference");
  PngOptions square;
  square.width = 800;
  square.panel_height = 700;
  RenderPath3dPng(name + ": path", {reference, vehicle, payload}, file("path.png"), square);
  written.push_back(file("path.png"));
  WriteFlightAnimation(log, name, file("animation.gif"));
  written.push_back(file("animation.gif"));
  return written;
}

void WriteFlightAnimation(const TimeSeries& log, const std::string& name, const std::string& path) {
  CableAnimation animation;
  animation.title = name;
  animation.t = log.times();
  animation.vehicle = Path(log, "x", "y", "z", "vehicle");
  animation.payload = Path(log, "xl", "yl", "zl", "payload");
  animation.reference = Path(log, "x_d", "y_d", "z_d", "reference");
  RenderCableAnimationGif(animation, path);
}

}  // namespace slung
