#include "closed_loop/cable_event_log.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "closed_loop/scenario_runner.h"
#include "config/paper_cases.h"
#include "config/scenario.h"
#include "slung_source_paths.h"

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

// Rows of `log` in mode `mode`.
std::vector<int> RowsInMode(const TimeSeries& log, double mode) {
  std::vector<int> rows;
  const Eigen::VectorXd m = log.Column("mode");
  for (int k = 0; k < m.size(); ++k) {
    if (m[k] == mode) rows.push_back(k);
  }
  return rows;
}

TEST(CableEventLogTest, EstimateIsHeldWhileSlackAndWindsOtherwise) {
  // The fast descent: with the hold the estimate cannot change while the cable is slack;
  // without it the position loop's demand winds it (the hold is what makes the difference).
  Scenario s = LoadScenario(SLUNG_SOURCE_DIR "/examples/scenarios/fast-descent-slack.yaml");
  for (bool hold : {true, false}) {
    s.hold_estimate_when_slack = hold;
    const FlightResult result = RunScenario(s);
    const std::vector<int> slack = RowsInMode(result.log, 1.0);
    ASSERT_GE(slack.size(), 10u);
    const Eigen::VectorXd m_hat = result.log.Column("m_hat");
    double spread = 0.0;
    for (int k : slack) spread = std::max(spread, std::abs(m_hat[k] - m_hat[slack.front()]));
    if (hold) {
      EXPECT_EQ(spread, 0.0);
    } else {
      EXPECT_GT(spread, 1e-3);
    }
  }
}

TEST(CableEventLogTest, SampledTautFlagHoldsTheEstimateFromTheNextSample) {
  // In a sampled loop the estimator reads the load cell's flag through a zero-order hold at
  // the sensor's period h ("taut_check"): the hold starts at the first sample after the cable
  // slackens, at most h late, and lasts until a sample sees it taut again. So m̂ is constant
  // from h after each slackening to its re-tightening; without the hold it winds there.
  Scenario s = LoadScenario(SLUNG_SOURCE_DIR "/examples/scenarios/fast-descent-slack.yaml");
  s.measurement.enabled = true;
  const double h = s.measurement.sensor.sample_period;
  for (bool hold : {true, false}) {
    s.hold_estimate_when_slack = hold;
    const FlightResult result = RunScenario(s);
    const nlohmann::json& changes = result.cable["mode_changes"];
    const TimeSeries& log = result.log;
    const Eigen::VectorXd m_hat = log.Column("m_hat");
    int checked = 0;
    double spread = 0.0;
    for (size_t i = 0; i + 1 < changes.size(); ++i) {
      if (changes[i]["mode"] != "slack") continue;
      const double from = changes[i]["time"].get<double>() + h;
      const double to = changes[i + 1]["time"].get<double>();
      int first = -1;
      for (int k = 0; k < log.size(); ++k) {
        if (log.time(k) < from || log.time(k) > to) continue;
        if (first < 0) first = k;
        spread = std::max(spread, std::abs(m_hat[k] - m_hat[first]));
        ++checked;
      }
    }
    ASSERT_GE(checked, 10) << "hold " << hold;
    if (hold) {
      EXPECT_EQ(spread, 0.0);
    } else {
      EXPECT_GT(spread, 1e-3);
    }
  }
}

TEST(CableEventLogTest, ControllersSeeThePayloadsDirectionWhileSlack) {
  // While slack (in the air or on the ground) the swing angles the controllers read are those
  // of the unit vector from the vehicle to the payload,
  // n = (p_l − p_q)/|p_l − p_q| = [sβ, −cβ sα, −cβ cα] (eq. 2).
  for (ControllerType controller : {ControllerType::kVarParam, ControllerType::kSmc}) {
    int checked = 0;
    for (const char* file : {"fast-descent-slack", "pickup-from-ground"}) {
      Scenario s =
          LoadScenario(std::string(SLUNG_SOURCE_DIR "/examples/scenarios/") + file + ".yaml");
      s.controller = controller;
      const FlightResult result = RunScenario(s);
      const TimeSeries& log = result.log;
      std::vector<int> slack = RowsInMode(log, 1.0);
      const std::vector<int> grounded = RowsInMode(log, 2.0);
      slack.insert(slack.end(), grounded.begin(), grounded.end());
      for (int k : slack) {
        const auto at = [&](const char* c) { return log.value(k, log.ColumnIndex(c)); };
        const Eigen::Vector3d r(at("xl") - at("x"), at("yl") - at("y"), at("zl") - at("z"));
        ASSERT_LE(r.norm(), s.vehicle.cable_length * (1 + 1e-6));
        const Eigen::Vector3d n = r.normalized();
        EXPECT_NEAR(at("beta_seen"), std::asin(n.x()), 1e-9) << file << " row " << k;
        EXPECT_NEAR(at("alpha_seen"), std::atan2(-n.y(), -n.z()), 1e-9) << file << " row " << k;
        ++checked;
      }
    }
    EXPECT_GT(checked, 10) << ControllerTypeName(controller);
  }
}

TEST(CableEventLogTest, PickUpFromTheGroundSnatchesThePayloadOff) {
  // The payload rests (at the ground's height, at rest, estimate held) until the cable reaches
  // its length; the snatch lifts it and the flight goes on taut.
  const Scenario s = LoadScenario(SLUNG_SOURCE_DIR "/examples/scenarios/pickup-from-ground.yaml");
  const FlightResult result = RunScenario(s);
  const nlohmann::json& cable = result.cable;
  ASSERT_GE(cable["mode_changes"].size(), 2u);
  EXPECT_EQ(cable["mode_changes"][0]["mode"], "on_ground_slack");
  EXPECT_EQ(cable["mode_changes"][0]["time"], 0.0);
  EXPECT_GE(cable["impacts"].get<int>(), 1);
  EXPECT_EQ(result.log.value(result.log.size() - 1, result.log.ColumnIndex("mode")), 0.0);
  const TimeSeries& log = result.log;
  const std::vector<int> grounded = RowsInMode(log, 2.0);
  ASSERT_GE(grounded.size(), 10u);
  for (int k : grounded) {
    EXPECT_NEAR(log.value(k, log.ColumnIndex("zl")), s.vehicle.ground_height, 1e-9);
    EXPECT_NEAR(log.value(k, log.ColumnIndex("vzl")), 0.0, 1e-9);
    EXPECT_EQ(log.value(k, log.ColumnIndex("tension")), 0.0);
    EXPECT_EQ(log.value(k, log.ColumnIndex("m_hat")), s.initial_mass_estimate);
  }
  // The payload ends above the ground, carried.
  EXPECT_GT(log.value(log.size() - 1, log.ColumnIndex("zl")), s.vehicle.ground_height + 1.0);
}

TEST(CableEventLogTest, GustSlackensTheCableWithUnboundedSteps) {
  // The gust example hovers at rest until its gust at 3 s. CVODE's unbounded steps used to
  // pass over the whole gust (exit 3: a negative tension while taut at a log sample inside
  // that step); the gust's breakpoints now restart the integrator at its start and end. The
  // flight matches one with steps bounded to 5 ms: same events, same snatch.
  Scenario s = LoadScenario(SLUNG_SOURCE_DIR "/examples/scenarios/gust-slack.yaml");
  s.integrator.max_step_size = 0.0;
  const FlightResult free_steps = RunScenario(s);
  s.integrator.max_step_size = 0.005;
  const FlightResult bounded = RunScenario(s);
  const nlohmann::json& a = free_steps.cable;
  const nlohmann::json& b = bounded.cable;
  ASSERT_GE(a["slack_intervals"].get<int>(), 1);
  ASSERT_EQ(a["mode_changes"].size(), b["mode_changes"].size());
  EXPECT_EQ(a["mode_changes"][0]["mode"], "slack");
  EXPECT_GT(a["mode_changes"][0]["time"].get<double>(), 3.0);
  for (size_t i = 0; i < a["mode_changes"].size(); ++i) {
    EXPECT_EQ(a["mode_changes"][i]["mode"], b["mode_changes"][i]["mode"]);
    EXPECT_NEAR(a["mode_changes"][i]["time"].get<double>(),
                b["mode_changes"][i]["time"].get<double>(), 1e-3);
  }
  EXPECT_NEAR(a["peak_tension"].get<double>(), b["peak_tension"].get<double>(),
              0.01 * b["peak_tension"].get<double>());
}

TEST(CableEventLogTest, ReboundsOfAnElasticSnatchEndCapturedNotChattering) {
  // The fast descent with restitution 0.5: the vehicle keeps pulling after the snatch, so the
  // payload's rebounds return ever sooner. Each rebound that would return within 1 ms is
  // captured; before, the rebounds came 0.07 ms apart and the flight stopped as chattering.
  Scenario s = LoadScenario(SLUNG_SOURCE_DIR "/examples/scenarios/fast-descent-slack.yaml");
  s.vehicle.cable_restitution = 0.5;
  const FlightResult result = RunScenario(s);
  const nlohmann::json& changes = result.cable["mode_changes"];
  EXPECT_GE(result.cable["impacts"].get<int>(), 3);
  ASSERT_FALSE(changes.empty());
  EXPECT_EQ(changes.back()["mode"], "taut");
  EXPECT_EQ(result.log.value(result.log.size() - 1, result.log.ColumnIndex("mode")), 0.0);
  for (size_t i = 1; i < changes.size(); ++i) {
    EXPECT_GE(changes[i]["time"].get<double>() - changes[i - 1]["time"].get<double>(), 1e-4);
  }
}

TEST(CableEventLogTest, ReleaseLeavesTheHookHanging) {
  // After the release the cable carries the hook alone: hovering at the set point at the end,
  // the tension is the hook's weight.
  const Scenario s = LoadScenario(SLUNG_SOURCE_DIR "/examples/scenarios/release-mid-flight.yaml");
  const FlightResult result = RunScenario(s);
  ASSERT_EQ(result.cable["releases"].size(), 1u);
  EXPECT_EQ(result.cable["releases"][0]["time"], s.payload_changes[0].time);
  EXPECT_EQ(result.cable["releases"][0]["payload_mass"], s.vehicle.payload_mass);
  const TimeSeries& log = result.log;
  const int last = log.size() - 1;
  EXPECT_NEAR(log.value(last, log.ColumnIndex("tension")), s.hook_mass * s.vehicle.gravity,
              0.05 * s.hook_mass * s.vehicle.gravity);
}

}  // namespace
}  // namespace slung
