#include "reports/paper_figures.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "closed_loop/tracking_flight.h"
#include "tests/common/scratch_directory.h"

namespace slung {
namespace {

namespace fs = std::filesystem;

using PaperFiguresTest = test::ScratchDirectoryTest;

ReproductionFlight ShortFlight(const PaperCase& c, ControllerType controller) {
  ReproductionFlight f;
  f.scenario = MakePaperScenario(c, controller);
  f.scenario.duration = 1.0;
  TrackingFlight flown = RunTrackingFlight(f.scenario);
  f.result = flown.result;
  f.tracking = flown.tracking;
  return f;
}

std::vector<ReproductionCase> TwoShortCases() {
  std::vector<ReproductionCase> cases(2);
  for (int i = 0; i < 2; ++i) {
    cases[i].paper = PaperCases()[i == 0 ? 1 : 3];
    cases[i].var_param = ShortFlight(cases[i].paper, ControllerType::kVarParam);
    cases[i].smc = ShortFlight(cases[i].paper, ControllerType::kSmc);
  }
  return cases;
}

TEST_F(PaperFiguresTest, ThreeFiguresPerCaseInCaseOrder) {
  const std::vector<ReproductionCase> cases = TwoShortCases();
  const std::vector<PaperFigure> figures = MakePaperFigures(cases);
  ASSERT_EQ(figures.size(), 6u);
  const std::vector<std::string> files = {
      "p2p-1-a-position-swing.png",   "p2p-1-b-errors.png",   "p2p-1-c-mass.png",
      "helix-1-a-position-swing.png", "helix-1-b-errors.png", "helix-1-c-mass.png"};
  const std::vector<size_t> panels = {5, 4, 1, 5, 4, 1};
  for (size_t i = 0; i < figures.size(); ++i) {
    EXPECT_EQ(figures[i].file, files[i]);
    EXPECT_EQ(figures[i].case_index, static_cast<int>(i / 3));
    ASSERT_EQ(figures[i].panels.size(), panels[i]) << files[i];
    EXPECT_NE(figures[i].caption.find(cases[i / 3].paper.paper_figure), std::string::npos);
    for (const Figure& f : figures[i].panels) {
      // The two unlabelled one-point series that make room for the legend come last.
      ASSERT_GE(f.series.size(), 4u);
      EXPECT_EQ(f.series.back().label, "");
      EXPECT_EQ(f.series.back().y.size(), 1u);
      EXPECT_EQ(f.series[0].label, "var-param");
      EXPECT_EQ(f.series[0].x.size(), static_cast<size_t>(cases[0].var_param.result.log.size()));
    }
  }
}

TEST_F(PaperFiguresTest, SkippedFiguresAreStatedInTheSection) {
  const std::vector<ReproductionCase> cases = TwoShortCases();
  const std::vector<PaperFigure> figures = MakePaperFigures(cases);
  const RenderedFigures off = RenderPaperFigures(figures, dir_.string(), false, 1, nullptr);
  EXPECT_TRUE(off.skipped);
  EXPECT_TRUE(off.files.empty());
  EXPECT_EQ(off.note, "figures were not requested (--no-figures)");
  EXPECT_FALSE(fs::exists(dir_ / "figures"));

  const char* old = std::getenv("SLUNG_GNUPLOT");
  const std::string saved = old ? old : "";
  ::setenv("SLUNG_GNUPLOT", "/nonexistent/gnuplot", 1);
  const RenderedFigures missing = RenderPaperFigures(figures, dir_.string(), true, 1, nullptr);
  old ? ::setenv("SLUNG_GNUPLOT", saved.c_str(), 1) : ::unsetenv("SLUNG_GNUPLOT");
  EXPECT_TRUE(missing.skipped);
  EXPECT_NE(missing.note.find("/nonexistent/gnuplot"), std::string::npos);

  ReportBuilder report("T");
  AddPaperFiguresSection(cases, figures, missing, &report);
  EXPECT_EQ(report.markdown(), "# T\n\n## Figures (paper Figs. 3–6)\n\n**Figures skipped:** " +
                                   missing.note +
                                   ". The tables above and `table3.csv` do not depend on them; "
                                   "the flights' logs are in `runs/`.\n\n");
}

}  // namespace
}  // namespace slung
