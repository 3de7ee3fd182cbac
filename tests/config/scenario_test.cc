#include "config/scenario.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "config/config_reader.h"

namespace slung {
namespace {

TEST(ScenarioTest, DefaultsAreThePapersValues) {
  const Scenario s = ParseScenario("", "empty.yaml");
  EXPECT_EQ(s.vehicle.quadrotor_mass, 1.008);
  EXPECT_EQ(s.vehicle.cable_length, 1.0);
  EXPECT_EQ(s.vehicle.inertia_diagonal, Eigen::Vector3d(11.9e-3, 11.9e-3, 20.8e-3));
  EXPECT_EQ(s.drag_mu1, 0.172);
  EXPECT_EQ(s.drag_mu2, 0.0025);
  EXPECT_EQ(s.trajectory.set_point, Eigen::Vector3d(1, 1, 1));
  EXPECT_EQ(s.heading, Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(s.initial_mass_estimate, 0.0);
  ASSERT_TRUE(s.gain_schedule);
  EXPECT_DOUBLE_EQ(s.gain_schedule->Evaluate(1.0).km, 1.0 / 3.0);
}

TEST(ScenarioTest, ResolvedScenarioReadsBackToItself) {
  const Scenario s = ParseScenario(R"(
name: round-trip
payload: {mass: 0.7}
trajectory:
  type: minimum_jerk
  waypoints: [{time: 0, position: [0, 0, 0]}, {time: 4, position: [1, 2, 1]}]
simulation: {integrator: cvode_bdf, relative_tolerance: 1e-7}
)",
                                   "x.yaml");
  const nlohmann::json resolved = ScenarioToJson(s);
  nlohmann::json yaml_friendly = resolved;
  yaml_friendly["controller"].erase("gain_schedule_description");
  const Scenario again = ParseScenario(yaml_friendly.dump(), "resolved.json");
  EXPECT_EQ(ScenarioToJson(again), resolved);
  EXPECT_EQ(again.trajectory.waypoints.size(), 2u);
}

TEST(ScenarioTest, WaypointErrorsNameTheElement) {
  try {
    ParseScenario(R"(
trajectory:
  type: minimum_jerk
  waypoints: [{time: 1, position: [0, 0, 0]}, {time: 1, position: [1, 1, 1]}]
)",
                  "w.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("w.yaml: key 'trajectory.waypoints[1].time'"));
  }
}

// The message of the ConfigError `yaml` raises ("" if none).
std::string ErrorOf(const std::string& yaml) {
  try {
    ParseScenario(yaml, "c.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ScenarioTest, CableRestitutionIsReadAndRangeChecked) {
  EXPECT_EQ(ParseScenario("name: r\n", "r.yaml").vehicle.cable_restitution, 0.0);
  EXPECT_EQ(
      ParseScenario("vehicle: {cable: {restitution: 0.4}}\n", "r.yaml").vehicle.cable_restitution,
      0.4);
  for (const char* bad : {"1.5", "-0.1"}) {
    const std::string message =
        ErrorOf(std::string("vehicle: {cable: {restitution: ") + bad + "}}\n");
    EXPECT_THAT(message, ::testing::HasSubstr("c.yaml"));
    EXPECT_THAT(message, ::testing::HasSubstr("vehicle.cable.restitution"));
    EXPECT_THAT(message, ::testing::HasSubstr("1"));
  }
}

TEST(ScenarioTest, KeyChecksNameTheirKey) {
  // The checks the key table runs once a section is read, each failing at its own key.
  EXPECT_THAT(ErrorOf("vehicle: {inertia: [0.01, 0, 0.02]}\n"),
              ::testing::HasSubstr("key 'vehicle.inertia': expected 3 positive"));
  EXPECT_THAT(ErrorOf("initial_state: {swing: [0, 1.5]}\n"),
              ::testing::HasSubstr("key 'initial_state.swing': expected |beta| < 1.5"));
  EXPECT_THAT(ErrorOf("controller: {heading: [0, 0, 1]}\n"),
              ::testing::HasSubstr("key 'controller.heading': expected a heading"));
  EXPECT_THAT(ErrorOf("simulation: {duration: 1, log_period: 2}\n"),
              ::testing::HasSubstr("key 'simulation.log_period': expected log_period <= duration"));
  EXPECT_EQ(ErrorOf("simulation: {duration: 2, log_period: 2}\n"), "");
}

TEST(ScenarioTest, TimesAreCheckedAgainstTheFilesDuration) {
  // Gusts and payload changes must start before the file's own simulation.duration, whatever
  // the default duration (20 s) is.
  const std::string wind = "disturbance: {drag: {enabled: true}}\n";
  EXPECT_EQ(ErrorOf(wind + "wind: {gusts: [{start: 30}]}\nsimulation: {duration: 40}\n"), "");
  EXPECT_THAT(ErrorOf(wind + "wind: {gusts: [{start: 15}]}\nsimulation: {duration: 10}\n"),
              ::testing::HasSubstr("key 'wind.gusts'"));
  EXPECT_EQ(ErrorOf("payload: {changes: [{time: 30, mass: 1}]}\nsimulation: {duration: 40}\n"), "");
  EXPECT_THAT(ErrorOf("payload: {changes: [{time: 15, mass: 1}]}\nsimulation: {duration: 10}\n"),
              ::testing::HasSubstr("key 'payload.changes'"));
}

TEST(ConfigReaderTest, NearestMatch) {
  EXPECT_EQ(EditDistance("kitten", "sitting"), 3);
  EXPECT_EQ(NearestMatch("duraton", {"duration", "log_period"}), "duration");
  EXPECT_EQ(NearestMatch("zzzzzzzz", {"duration", "log_period"}), "");
}

}  // namespace
}  // namespace slung
