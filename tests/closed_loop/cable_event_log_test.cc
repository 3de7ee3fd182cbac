#include "closed_loop/cable_event_log.h"

#include <gtest/gtest.h>

#include "closed_loop/scenario_runner.h"
#include "config/paper_cases.h"
#include "config/scenario.h"

namespace slung {
namespace {

TEST(CableEventLogTest, PaperCasesNeverGoSlack) {
  // The paper's Assumption 3 holds in its own flights: no cable event, tension always > 0.
  for (const PaperCase& paper_case : PaperCases()) {
    for (ControllerType controller : {ControllerType::kVarParam, ControllerType::kSmc}) {
      const FlightResult result = RunScenario(MakePaperScenario(paper_case, controller));
      EXPECT_EQ(result.cable["slack_intervals"], 0);
      EXPECT_EQ(result.cable["impacts"], 0);
      EXPECT_TRUE(result.cable["mode_changes"].empty());
      EXPECT_GT(result.log.Column("tension").minCoeff(), 0.0);
      EXPECT_EQ(result.log.Column("mode").maxCoeff(), 0.0);
    }
  }
}

TEST(CableEventLogTest, SlackIntervalsAndTimeFollowTheModeChanges) {
  // A fast descent slackens the cable and a snatch tightens it again; the summary's slack
  // time is the gap between the two events, and the log has tension 0 exactly while slack.
  Scenario s = LoadScenario(SLUNG_SOURCE_DIR "/examples/scenarios/fast-descent-slack.yaml");
  const FlightResult result = RunScenario(s);
  const nlohmann::json& cable = result.cable;
  ASSERT_GE(cable["mode_changes"].size(), 2u);
  EXPECT_EQ(cable["mode_changes"][0]["mode"], "slack");
  EXPECT_EQ(cable["mode_changes"][1]["mode"], "taut");
  EXPECT_GE(cable["impacts"].get<int>(), 1);
  EXPECT_GT(cable["impact_energy"].get<double>(), 0.0);
  if (cable["mode_changes"].size() == 2) {
    EXPECT_DOUBLE_EQ(cable["slack_time"].get<double>(),
                     cable["mode_changes"][1]["time"].get<double>() -
                         cable["mode_changes"][0]["time"].get<double>());
  }
  const Eigen::VectorXd mode = result.log.Column("mode");
  const Eigen::VectorXd tension = result.log.Column("tension");
  for (int k = 0; k < mode.size(); ++k) {
    if (mode[k] == 1.0) {
      EXPECT_EQ(tension[k], 0.0) << "sample " << k;
    }
  }
}

}  // namespace
}  // namespace slung
