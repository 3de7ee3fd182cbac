#include "analysis/gnuplot.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "common/atomic_file.h"
#include "tests/common/scratch_directory.h"

namespace slung {
namespace {

namespace fs = std::filesystem;

class GnuplotTest : public slung::test::ScratchDirectoryTest {
 protected:
  void TearDown() override {
    // Keep the PNGs for a look when SLUNG_KEEP_TEST_PLOTS is set.
    if (std::getenv("SLUNG_KEEP_TEST_PLOTS") == nullptr) ScratchDirectoryTest::TearDown();
  }
};

Figure DampedSine(const std::string& title, double decay) {
  Figure f{title, "time [s]", "swing angle [rad]", {}};
  PlotSeries a{"alpha (decay " + std::to_string(decay) + ")", {}, {}};
  PlotSeries b{"beta", {}, {}};
  for (int k = 0; k <= 500; ++k) {
    const double t = 0.02 * k;
    a.x.push_back(t);
    a.y.push_back(0.3 * std::exp(-decay * t) * std::sin(3.0 * t));
    b.x.push_back(t);
    b.y.push_back(0.2 * std::exp(-decay * t) * std::cos(3.0 * t));
  }
  f.series = {a, b};
  return f;
}

bool HasPngSignature(const std::string& bytes) {
  static const std::string kSignature = "\x89PNG\r\n\x1a\n";
  return bytes.compare(0, kSignature.size(), kSignature) == 0;
}

TEST_F(GnuplotTest, RendersSinglePanelPng) {
  if (!IsGnuplotAvailable()) GTEST_SKIP() << "gnuplot not found; figures are skipped";
  const std::string path = (dir_ / "single.png").string();
  RenderPng(DampedSine("Payload swing (it's a test)", 0.3), path);
  const std::string bytes = ReadFile(path);
  EXPECT_TRUE(HasPngSignature(bytes));
  EXPECT_GT(bytes.size(), 1000u);
  // Only the PNG: no temporary files next to it.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
}

TEST_F(GnuplotTest, RendersStackedPanels) {
  if (!IsGnuplotAvailable()) GTEST_SKIP() << "gnuplot not found; figures are skipped";
  const std::string path = (dir_ / "stacked.png").string();
  Figure position{"Position error", "time [s]", "error [m]", {}};
  PlotSeries ex{"e_x", {}, {}};
  for (int k = 0; k <= 100; ++k) {
    ex.x.push_back(0.1 * k);
    ex.y.push_back(k == 50 ? std::nan("") : std::exp(-0.1 * k));  // a gap at NaN
  }
  position.series = {ex};
  PngOptions options;
  options.title = "3x1 test figure";
  RenderPng({position, DampedSine("Swing", 0.5), DampedSine("Swing, slower decay", 0.1)}, path,
            options);
  EXPECT_TRUE(HasPngSignature(ReadFile(path)));
}

TEST_F(GnuplotTest, ScriptQuotesLabelsAndLaysOutPanels) {
  Figure f = DampedSine("it's", 1.0);
  PngOptions options;
  options.columns = 2;
  const std::string script =
      MakeGnuplotScript({f, f, f, f}, "/tmp/d.dat", "/tmp/o.png", options, "png");
  EXPECT_THAT(script, ::testing::HasSubstr("set multiplot layout 2,2"));
  EXPECT_THAT(script, ::testing::HasSubstr("set title 'it''s'"));
  EXPECT_THAT(script, ::testing::HasSubstr("index 7 "));  // 4 panels × 2 series
  EXPECT_THAT(script, ::testing::HasSubstr("size 1000,680"));
}

TEST_F(GnuplotTest, ShadedIntervalsAreRectanglesBehindTheirPanelOnly) {
  Figure shaded = DampedSine("slack", 1.0);
  shaded.shaded = {{0.5, 1.5}, {2.0, 2.25}};
  const Figure plain = DampedSine("taut", 1.0);
  const std::string script = MakeGnuplotScript({shaded, plain}, "d", "o", PngOptions{}, "png");
  EXPECT_THAT(script, ::testing::HasSubstr("set object 1 rect from first 0.5, graph 0 to first "
                                           "1.5, graph 1 behind"));
  EXPECT_THAT(script, ::testing::HasSubstr("set object 2 rect from first 2, graph 0 to first "
                                           "2.25, graph 1 behind"));
  // Cleared before the next panel, which has none.
  const size_t unset = script.find("unset object");
  ASSERT_NE(unset, std::string::npos);
  EXPECT_LT(unset, script.find("set title 'taut'"));
  EXPECT_EQ(MakeGnuplotScript({plain}, "d", "o", PngOptions{}, "png").find("object"),
            std::string::npos);
}

// A panel whose axis starts at y_min fixes only that end, and the next panel autoscales again.
TEST_F(GnuplotTest, YAxisStartIsFixedForItsPanelOnly) {
  Figure magnitude = DampedSine("magnitude", 1.0);
  magnitude.y_min = 0.0;
  const Figure plain = DampedSine("plain", 1.0);
  const std::string script =
      MakeGnuplotScript({plain, magnitude, plain}, "d", "o", PngOptions{}, "png");
  const size_t fixed = script.find("set yrange [0:*]");
  ASSERT_NE(fixed, std::string::npos);
  EXPECT_GT(fixed, script.find("set title 'magnitude'"));
  // No headroom below the fixed end (gnuplot would extend it by the offset), restored after.
  EXPECT_NE(script.find("set offsets graph 0, graph 0, graph 0.05, 0\n", fixed), std::string::npos);
  const size_t reset = script.find("set yrange [*:*]");
  ASSERT_NE(reset, std::string::npos);
  EXPECT_GT(reset, fixed);
  EXPECT_GT(reset, script.rfind("set title 'plain'"));
  EXPECT_NE(script.find("set offsets graph 0, graph 0, graph 0.05, graph 0.05", reset),
            std::string::npos);
  EXPECT_EQ(MakeGnuplotScript({plain, plain}, "d", "o", PngOptions{}, "png").find("yrange"),
            std::string::npos);
}

// A curve given a line type keeps that colour whatever its place; the others go by position.
TEST_F(GnuplotTest, ALineTypeFixesACurvesColour) {
  Figure by_position = DampedSine("by position", 1.0);
  Figure fixed = by_position;
  fixed.title = "fixed";
  fixed.series[1].line_type = 3;
  const std::string script = MakeGnuplotScript({by_position, fixed}, "d", "o", PngOptions{}, "png");
  const size_t second = script.find("set title 'fixed'");
  ASSERT_NE(second, std::string::npos);
  ASSERT_NE(script.find("linetype 3", second), std::string::npos);
  EXPECT_EQ(script.find("linetype"), script.find("linetype 3", second));
  EXPECT_EQ(script.find("linetype", script.find("linetype 3") + 1), std::string::npos);
  fixed.series[1].line_type = -1;
  EXPECT_THROW(RenderPng(fixed, (dir_ / "bad.png").string()), std::invalid_argument);
}

TEST_F(GnuplotTest, LegendsStayOutOfTheAxesAndSingleCurvesHaveNone) {
  Figure one{"one curve", "t [s]", "y [m]", {{"only", {0.0, 1.0}, {0.0, 1.0}}}};
  const Figure two = DampedSine("two curves", 1.0);
  PngOptions options;
  const std::string below = MakeGnuplotScript({one, two}, "d", "o", options, "png");
  EXPECT_THAT(below, ::testing::HasSubstr("set key below horizontal"));
  EXPECT_THAT(below, ::testing::HasSubstr("index 0 using 1:2 with lines linewidth 2 notitle"));
  EXPECT_THAT(below, ::testing::HasSubstr("title 'beta'"));
  EXPECT_THAT(below, ::testing::Not(::testing::HasSubstr("title 'only'")));
  options.legend = LegendPlacement::kOutsideRight;
  EXPECT_THAT(MakeGnuplotScript({two}, "d", "o", options, "png"),
              ::testing::HasSubstr("set key outside right"));
}

// A pendulum swinging under a vehicle flying along x: 2 s of samples at 0.01 s.
CableAnimation Pendulum() {
  CableAnimation a;
  a.title = "pendulum";
  for (int k = 0; k <= 200; ++k) {
    const double t = 0.01 * k, swing = 0.3 * std::sin(3.0 * t);
    a.t.push_back(t);
    a.vehicle.x.push_back(t);
    a.vehicle.y.push_back(0.0);
    a.vehicle.z.push_back(1.0);
    a.payload.x.push_back(t + std::sin(swing));
    a.payload.y.push_back(0.0);
    a.payload.z.push_back(1.0 - std::cos(swing));
  }
  return a;
}

TEST_F(GnuplotTest, AnimationHasOneFramePerPeriodAndTheLast) {
  CableAnimation a = Pendulum();
  a.frame_period = 0.25;
  const std::string script = MakeCableAnimationScript(a, "d", "o.gif");
  EXPECT_THAT(script, ::testing::HasSubstr("set terminal gif animate delay 5"));
  size_t frames = 0;
  for (size_t at = script.find("splot"); at != std::string::npos; at = script.find("splot", at + 1))
    ++frames;
  EXPECT_EQ(frames, 9u);  // t = 0, 0.25, ..., 2
  EXPECT_THAT(script, ::testing::HasSubstr("t = 2.00 s"));
  EXPECT_THAT(script, ::testing::HasSubstr("index 10 using 1:2:3 with linespoints"));  // 2 + 8
  EXPECT_THAT(script, ::testing::HasSubstr("every ::0::200 "));  // the trail up to the last sample
}

TEST_F(GnuplotTest, RendersAnAnimatedGifAndA3dPath) {
  if (!IsGnuplotAvailable()) GTEST_SKIP() << "gnuplot not found; figures are skipped";
  const CableAnimation a = Pendulum();
  const std::string gif = (dir_ / "pendulum.gif").string();
  RenderCableAnimationGif(a, gif);
  EXPECT_EQ(ReadFile(gif).substr(0, 6), "GIF89a");
  const std::string png = (dir_ / "path.png").string();
  RenderPath3dPng("path", {a.vehicle, a.payload}, png);
  EXPECT_TRUE(HasPngSignature(ReadFile(png)));
  CableAnimation bad = a;
  bad.payload.z.pop_back();
  EXPECT_THROW(RenderCableAnimationGif(bad, (dir_ / "bad.gif").string()), std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir_ / "bad.gif"));
}

TEST_F(GnuplotTest, InvalidFiguresAreRejectedBeforeRunningGnuplot) {
  const std::string path = (dir_ / "bad.png").string();
  EXPECT_THROW(RenderPng(std::vector<Figure>{}, path), std::invalid_argument);
  EXPECT_THROW(RenderPng(Figure{"empty", "x", "y", {}}, path), std::invalid_argument);
  EXPECT_THROW(RenderPng(Figure{"t", "x", "y", {{"s", {1.0, 2.0}, {1.0}}}}, path),
               std::invalid_argument);
  EXPECT_FALSE(fs::exists(path));
}

TEST_F(GnuplotTest, MissingGnuplotIsDetected) {
  const char* previous = std::getenv("SLUNG_GNUPLOT");
  const std::string saved = previous ? previous : "";
  ::setenv("SLUNG_GNUPLOT", "/nonexistent/gnuplot-binary", 1);
  EXPECT_FALSE(IsGnuplotAvailable());
  const std::string path = (dir_ / "never.png").string();
  EXPECT_THROW(RenderPng(DampedSine("x", 1.0), path), GnuplotError);
  EXPECT_FALSE(fs::exists(path));
  if (previous) {
    ::setenv("SLUNG_GNUPLOT", saved.c_str(), 1);
  } else {
    ::unsetenv("SLUNG_GNUPLOT");
  }
}

}  // namespace
}  // namespace slung
