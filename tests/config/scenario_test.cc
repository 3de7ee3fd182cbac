#include "config/scenario.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "config/config_reader.h"
#include "tests/common/scratch_directory.h"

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

TEST(ScenarioTest, PayloadOnTheGroundNeedsTheVehicleWithinACableLengthAbove) {
  const Scenario s = ParseScenario(
      "payload: {initial: on_ground, ground_height: 0.5}\ninitial_state: {position: [0, 0, 1]}\n",
      "g.yaml");
  EXPECT_TRUE(s.payload_on_ground);
  EXPECT_EQ(s.vehicle.ground_height, 0.5);
  EXPECT_FALSE(std::isfinite(ParseScenario("name: h\n", "h.yaml").vehicle.ground_height));
  // Below the ground, on it, or too high for the payload to rest there with the cable slack.
  for (const char* z : {"0.2", "0.5", "1.5", "2"}) {
    const std::string message =
        ErrorOf(std::string("payload: {initial: on_ground, ground_height: 0.5}\n"
                            "initial_state: {position: [0, 0, ") +
                z + "]}\n");
    EXPECT_THAT(message, ::testing::HasSubstr("c.yaml"));
    EXPECT_THAT(message, ::testing::HasSubstr("initial_state.position"));
    EXPECT_THAT(message, ::testing::HasSubstr("(0.5, 1.5)"));
  }
  EXPECT_THAT(ErrorOf("payload: {initial: lying}\n"), ::testing::HasSubstr("payload.initial"));
  EXPECT_THAT(ErrorOf("payload: {ground_height: 1}\n"),
              ::testing::HasSubstr("payload.ground_height"));
  EXPECT_THAT(ErrorOf("payload: {initial: on_ground}\n"
                      "initial_state: {position: [0, 0, 0.5], swing: [0.1, 0]}\n"),
              ::testing::HasSubstr("initial_state.swing"));
}

TEST(ScenarioTest, ReleaseLeavesTheHookOnTheCable) {
  const Scenario s = ParseScenario(
      "payload: {mass: 1, hook_mass: 0.07, changes: [{time: 2, release: true}]}\n", "r.yaml");
  ASSERT_EQ(s.payload_changes.size(), 1u);
  EXPECT_TRUE(s.payload_changes[0].release);
  EXPECT_EQ(s.payload_changes[0].mass, 0.07);
  EXPECT_EQ(s.final_payload_mass(), 0.07);
  EXPECT_THAT(ErrorOf("payload: {changes: [{time: 2, release: true, mass: 0.1}]}\n"),
              ::testing::HasSubstr("mass"));
  EXPECT_THAT(ErrorOf("payload: {changes: [{time: 2}]}\n"), ::testing::HasSubstr("mass"));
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

TEST(ScenarioTest, OptionalSectionsAreOnWhilePresent) {
  // Absent: off and not in summary.json. Present, even empty: on, with every key at its default.
  const nlohmann::json none = ScenarioToJson(ParseScenario("", "c.yaml"));
  for (const char* section : {"rotors", "wind", "measurement"}) {
    EXPECT_FALSE(none.contains(section)) << section;
  }
  const Scenario s = ParseScenario("rotors: {}\nwind: {}\nmeasurement: {}\n", "c.yaml");
  EXPECT_TRUE(s.rotors.enabled && s.wind.enabled && s.measurement.enabled);
  const nlohmann::json all = ScenarioToJson(s);
  EXPECT_EQ(all["rotors"]["max_thrust"], RotorConfiguration{}.max_thrust);
  EXPECT_EQ(all["rotors"]["thrust_to_weight"],
            4.0 * s.rotors.configuration.max_thrust /
                ((s.vehicle.quadrotor_mass + s.vehicle.payload_mass) * s.vehicle.gravity));
  EXPECT_EQ(all["wind"]["gusts"], nlohmann::json::array());
  EXPECT_EQ(all["measurement"]["sample_period"], 0.005);
  // Keys of a sub-section that is not used are neither accepted nor written.
  EXPECT_EQ(all["measurement"]["swing_estimator"], nlohmann::json({{"type", "none"}}));
  EXPECT_TRUE(all["measurement"]["noise"].contains("swing_rate"));
}

TEST(ScenarioTest, KeysThatDependOnOthers) {
  // A derived default: the turbulence's airspeed is the mean wind speed, at least 1 m/s.
  EXPECT_EQ(ParseScenario("wind: {mean: [3, 4, 0]}\n", "c.yaml").wind.dryden.airspeed, 5.0);
  EXPECT_EQ(ParseScenario("wind: {mean: [0.3, 0, 0]}\n", "c.yaml").wind.dryden.airspeed, 1.0);
  EXPECT_EQ(ParseScenario("wind: {mean: [3, 4, 0], turbulence: {airspeed: 2}}\n", "c.yaml")
                .wind.dryden.airspeed,
            2.0);
  // Keys used with one choice only, whichever order the file gives them in.
  EXPECT_THAT(ErrorOf("measurement: {swing_estimator: {process_noise: 1}}\n"),
              ::testing::HasSubstr("key 'measurement.swing_estimator.process_noise': only used "
                                   "with type: kalman"));
  EXPECT_THAT(ErrorOf("measurement: {noise: {swing: 0.01, swing_rate: 0.1}, "
                      "swing_estimator: {type: kalman}}\n"),
              ::testing::HasSubstr("key 'measurement.noise.swing_rate': not used with the kalman"));
  EXPECT_THAT(ErrorOf("measurement: {swing_estimator: {type: kalman}}\n"),
              ::testing::HasSubstr("key 'measurement.noise.swing': the kalman swing estimator "
                                   "needs a positive angle noise"));
  EXPECT_EQ(ErrorOf("measurement: {swing_estimator: {type: kalman, process_noise: 1}, "
                    "noise: {swing: 0.01}}\n"),
            "");
  // A range given by another key.
  EXPECT_THAT(ErrorOf("rotors: {min_thrust: 7}\n"),
              ::testing::HasSubstr("key 'rotors.min_thrust': expected min_thrust < max_thrust"));
  EXPECT_EQ(ErrorOf("rotors: {min_thrust: 7, max_thrust: 8}\n"), "");
  // Unknown keys inside an optional section's sub-sections get the nearest valid one.
  EXPECT_THAT(ErrorOf("wind: {turbulence: {sigmaa: [1, 1, 1]}}\n"), ::testing::HasSubstr("sigma"));
}

TEST(ScenarioTest, PlausibilityLimitsAndTheLogBudget) {
  // A mass of 1e40 kg would fly (the vehicle frozen) instead of failing.
  EXPECT_THAT(ErrorOf("payload: {mass: 1e40}\n"),
              ::testing::HasSubstr("key 'payload.mass': expected a positive number at most 100 kg "
                                   "(a plausibility limit"));
  EXPECT_EQ(ErrorOf("payload: {mass: 100}\n"), "");
  EXPECT_THAT(ErrorOf("simulation: {duration: 1e9}\n"),
              ::testing::HasSubstr("key 'simulation.duration'"));
  // The log is bounded before anything is flown: 10^9 rows would fill the memory.
  EXPECT_THAT(ErrorOf("simulation: {log_period: 1e-8}\n"),
              ::testing::HasSubstr("key 'simulation.log_period': expected at most "
                                   "simulation.max_log_rows = 1000000 rows of trajectory.csv, got "
                                   "duration / log_period + 1 = 200000000"));
  // 10^6 rows pass, 10^6 + 1 do not.
  EXPECT_EQ(ErrorOf("simulation: {duration: 9999.99, log_period: 0.01}\n"), "");
  EXPECT_NE(ErrorOf("simulation: {duration: 10000, log_period: 0.01}\n"), "");
  EXPECT_EQ(ErrorOf("simulation: {log_period: 1e-5, max_log_rows: 2000001}\n"), "");
}

TEST(ScenarioTest, HugeQuaternionEntriesNormalise) {
  // The plain norm of [1e308, 1e308, 0, 0] overflows; the rotation it names is still valid.
  const Scenario s = ParseScenario("initial_state: {quaternion: [1e308, 1e308, 0, 0]}\n", "q.yaml");
  EXPECT_NEAR(s.initial_quaternion[0], std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(s.initial_quaternion[1], std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(s.initial_quaternion.norm(), 1.0, 1e-15);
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

class ScenarioScheduleFileTest : public test::ScratchDirectoryTest {};

// A schedule file is parsed once per distinct text: scenarios naming the same file share the
// schedule, and a changed file is read again.
TEST_F(ScenarioScheduleFileTest, ScheduleFileIsReadOncePerText) {
  const auto write = [&](double km) {
    const std::string gains = "kpq: [1, 1, 6], kdq: [3, 3, 7], kpl: [0, 0], kdl: [0, 0], km: ";
    std::ofstream(Path("k.yaml")) << "type: knots\nknots:\n  - {mass: 0.0, " << gains << km
                                  << "}\n  - {mass: 2.0, " << gains << km << "}\n";
  };
  write(0.25);
  const std::string text = "controller: {gain_schedule: k.yaml}\n";
  const Scenario a = ParseScenario(text, "a.yaml", Path(""));
  const Scenario b = ParseScenario(text, "b.yaml", Path(""));
  EXPECT_EQ(a.gain_schedule.get(), b.gain_schedule.get());
  EXPECT_EQ(a.gain_schedule->Evaluate(1.0).km, 0.25);
  write(0.5);
  const Scenario c = ParseScenario(text, "c.yaml", Path(""));
  EXPECT_EQ(c.gain_schedule->Evaluate(1.0).km, 0.5);
  EXPECT_EQ(a.gain_schedule->Evaluate(1.0).km, 0.25);
}

// A directory, the empty name (also what a bare YAML tag such as `!paper` reads as) and a
// missing file are configuration errors naming the key, never an I/O exception.
TEST_F(ScenarioScheduleFileTest, RefusesADirectoryOrAnEmptyNameAsTheScheduleFile) {
  std::filesystem::create_directories(Path("dir"));
  const auto error_of = [&](const std::string& text) -> std::string {
    try {
      ParseScenario(text, "s.yaml", Path(""));
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_THAT(error_of("controller: {gain_schedule: dir}\n"),
              ::testing::AllOf(::testing::HasSubstr("key 'controller.gain_schedule'"),
                               ::testing::HasSubstr("is a directory")));
  EXPECT_THAT(error_of("controller: {gain_schedule: .}\n"), ::testing::HasSubstr("is a directory"));
  EXPECT_THAT(error_of("controller: {gain_schedule: !paper}\n"),
              ::testing::HasSubstr("expected 'paper' or a gain-schedule file, got ''"));
  EXPECT_THAT(error_of("controller: {gain_schedule: missing.yaml}\n"),
              ::testing::HasSubstr("cannot open gain schedule file"));
}

TEST(ConfigReaderTest, NearestMatch) {
  EXPECT_EQ(EditDistance("kitten", "sitting"), 3);
  EXPECT_EQ(NearestMatch("duraton", {"duration", "log_period"}), "duration");
  EXPECT_EQ(NearestMatch("zzzzzzzz", {"duration", "log_period"}), "");
}

}  // namespace
}  // namespace slung
