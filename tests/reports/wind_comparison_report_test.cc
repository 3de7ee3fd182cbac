// The wind comparison section: every scenario flown by every controller, the steady offset of
// each law as the theory predicts it, and the same text whatever the thread count.
#include "reports/wind_comparison_report.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "config/config_error.h"
#include "config/scenario_overlay.h"
#include "reports/real_conditions_report.h"
#include "slung_source_paths.h"

namespace slung {
namespace {

using ::testing::HasSubstr;

std::vector<std::string> WindFiles() {
  std::vector<std::string> files;
  for (const std::string& name : WindComparisonExampleNames()) {
    files.push_back(std::string(SLUNG_SOURCE_DIR) + "/examples/scenarios/" + name + ".yaml");
  }
  return files;
}

TEST(WindComparisonReportTest, EveryControllerFliesEveryScenarioWithARow) {
  const std::vector<WindComparisonFlight> flights = RunWindComparison(WindFiles(), 2);
  // Every controller on every file; the tracking case (the helix, last) also has the variants.
  const size_t n = WindComparisonControllers().size();
  const size_t variants = WindComparisonTrackingVariants().size();
  ASSERT_EQ(flights.size(), WindFiles().size() * n + variants);
  for (size_t i = 0; i < flights.size(); ++i) {
    const WindComparisonFlight& f = flights[i];
    EXPECT_EQ(f.failure, "") << f.file << " " << WindComparisonLabel(f);
    const size_t in_file = i < 2 * n ? i % n : i - 2 * n;
    EXPECT_EQ(f.controller, in_file < n ? WindComparisonControllers()[in_file]
                                        : std::string("disturbance_adaptive"));
    EXPECT_EQ(f.sets.empty(), in_file < n);
    EXPECT_STREQ(ControllerTypeName(f.scenario.controller), f.controller.c_str());
  }
  // The helix: its variants carry the drag feedforward, the last the printed zero reference.
  const WindComparisonFlight& fed = flights[3 * n];
  const WindComparisonFlight& zero = flights[3 * n + 1];
  ASSERT_EQ(fed.scenario.trajectory.type, TrajectorySpec::Type::kHelix);
  EXPECT_TRUE(fed.scenario.drag_compensation);
  EXPECT_EQ(fed.scenario.swing_reference, SwingReference::kAcceleration);
  EXPECT_EQ(zero.scenario.swing_reference, SwingReference::kZero);
  EXPECT_EQ(WindComparisonLabel(zero),
            "disturbance_adaptive, drag_compensation=true, swing_reference=zero");
  // Leaning into the turn removes most of the swing loop's push (docs/disturbance.md §10
  // predicts a ratio of 0.18 with R = R_d, about 0.3 with the attitude loop's lag).
  EXPECT_LT(fed.metrics.steady_state_position_error,
            0.5 * zero.metrics.steady_state_position_error);
  // The steady 3-m/s wind: only the law with a horizontal integrator removes the offset
  // (docs/disturbance.md §4); the proportional laws keep one of the order of F/(m_q k_p).
  const WindComparisonFlight& var_param = flights[0];
  const WindComparisonFlight& adaptive = flights[1];
  const Eigen::Vector3d w = var_param.scenario.wind.mean;
  const double force =
      var_param.scenario.drag_mu1 * w.norm() + var_param.scenario.drag_mu2 * w.squaredNorm();
  const double offset = force / var_param.scenario.vehicle.quadrotor_mass;  // k_p = 1 (Table 2)
  EXPECT_GT(var_param.metrics.steady_state_position_error, 0.9 * offset);
  EXPECT_LT(adaptive.metrics.steady_state_position_error, 0.01 * offset);
  // The figure: two panels per scenario, magnitudes on axes that start at 0, all data on them.
  const std::vector<Figure> panels = WindComparisonPanels(flights);
  ASSERT_EQ(panels.size(), 2 * WindFiles().size() + 2);  // the helix's zoomed pair
  EXPECT_EQ(panels[6].series.size(), 1 + variants);      // its disturbance-adaptive flights
  // A flight has one colour in both of the helix's rows: its line type in the full panel.
  std::map<std::string, int> line_types;
  for (const PlotSeries& series : panels[4].series) {
    EXPECT_GT(series.line_type, 0) << series.label;
    line_types[series.label] = series.line_type;
  }
  EXPECT_EQ(line_types.size(), panels[4].series.size());
  for (int zoomed : {6, 7}) {
    for (const PlotSeries& series : panels[zoomed].series) {
      ASSERT_EQ(line_types.count(series.label), 1u) << series.label;
      EXPECT_EQ(series.line_type, line_types[series.label]) << series.label;
    }
  }
  for (const Figure& panel : panels) {
    EXPECT_EQ(panel.y_min, 0.0) << panel.title;
    EXPECT_GE(panel.series.size(), n) << panel.title;
    for (const PlotSeries& series : panel.series) {
      for (double y : series.y) EXPECT_GE(y, 0.0) << panel.title << " " << series.label;
    }
  }
  const ReportSection section = WindComparisonSection(flights, ::testing::TempDir(), false);
  EXPECT_EQ(section.title, std::string(kWindComparisonTitle));
  for (const WindComparisonFlight& f : flights) {
    EXPECT_THAT(section.markdown,
                HasSubstr("| `" + f.scenario.name + "` | " + WindComparisonLabel(f) + " |"));
  }
  EXPECT_EQ(section.markdown,
            WindComparisonSection(RunWindComparison(WindFiles(), 1), ::testing::TempDir(), false)
                .markdown);
}

// At a set point the desired swing is zero whatever the reference (p̈_d = 0), so the two swing
// references fly the same law and the same flight: the set-point cases have no variants.
TEST(WindComparisonReportTest, SwingReferenceChangesNothingAtASetPoint) {
  const std::string steady = WindFiles()[0];
  std::vector<FlightResult> results;
  for (const char* reference : {"acceleration", "zero"}) {
    Scenario s = LoadScenarioWithSets(
        steady, {"controller.swing_reference=" + std::string(reference), "simulation.duration=5"});
    ASSERT_EQ(s.trajectory.type, TrajectorySpec::Type::kSetPoint);
    FlightResult r;
    RunMetrics m;
    ASSERT_EQ(FlyAndMeasure(s, &r, &m), "");
    results.push_back(std::move(r));
  }
  ASSERT_EQ(results[0].log.size(), results[1].log.size());
  EXPECT_EQ(results[0].log.Column("x"), results[1].log.Column("x"));
  EXPECT_EQ(results[0].log.Column("alpha"), results[1].log.Column("alpha"));
}

TEST(WindComparisonReportTest, BadInputStopsBeforeAnyFlightAndSkippedStatesWhy) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "wind";
  std::filesystem::create_directories(dir);
  const std::string bad = (dir / "bad.yaml").string();
  std::ofstream(bad) << "wind: {mean: [1, 0]}\n";
  EXPECT_THROW(RunWindComparison({WindFiles()[0], bad}, 1), ConfigError);
  const ReportSection section = SkippedWindComparisonSection("no scenarios here");
  EXPECT_EQ(section.markdown, "Skipped: no scenarios here.\n");
  EXPECT_TRUE(section.figures.empty());
}

}  // namespace
}  // namespace slung
