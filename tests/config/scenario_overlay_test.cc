#include "config/scenario_overlay.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "config/config_error.h"

namespace slung {
namespace {

using ::testing::HasSubstr;

const char kScenario[] = "payload: {mass: 0.5}\nsimulation: {duration: 4}\n";

std::string ErrorOf(const ScenarioOverlay::Values& overrides) {
  try {
    ScenarioOverlay(kScenario, "dir/s.yaml", overrides, "sweep.yaml (overrides)");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ScenarioOverlayTest, SetsNestedKeysOverTheScenario) {
  const ScenarioOverlay overlay(kScenario, "dir/s.yaml",
                                {{"wind.mean", "[1, 0, 0]"}, {"payload.mass", "0.8"}}, "sweep");
  const Scenario s =
      overlay.Parse({{"controller.initial_mass_estimate", "0.25"}}, 42, "sweep", "flight");
  EXPECT_EQ(s.vehicle.payload_mass, 0.8);
  EXPECT_EQ(s.duration, 4.0);
  EXPECT_TRUE(s.wind.enabled);
  EXPECT_EQ(s.wind.mean, Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(s.initial_mass_estimate, 0.25);
  EXPECT_EQ(s.seed, 42u);
  // The per-flight values do not stay in the overlay.
  EXPECT_EQ(overlay.Parse({}, 1, "sweep", "flight").initial_mass_estimate, 0.0);
  EXPECT_NE(overlay.Text({}, 1, "sweep"), overlay.Text({}, 2, "sweep"));
}

// Parse reads the flight from the parsed tree; reading its merged text gives the same scenario,
// and a rejected value the same message (naming the merged text's line).
TEST(ScenarioOverlayTest, ParseReadsWhatTheMergedTextSays) {
  const ScenarioOverlay overlay(kScenario, "dir/s.yaml", {{"payload.mass", "0.8"}}, "sweep");
  const ScenarioOverlay::Values values = {{"controller.initial_mass_estimate", "0.25"},
                                          {"vehicle.cable_length", "1.2000000000000002"},
                                          {"wind.mean", "[1, 0.5, 0]"}};
  const Scenario parsed = overlay.Parse(values, 7, "sweep", "flight");
  const Scenario read = ParseScenario(overlay.Text(values, 7, "sweep"), "flight", "dir");
  EXPECT_EQ(ScenarioToJson(parsed).dump(), ScenarioToJson(read).dump());
  EXPECT_EQ(parsed.vehicle.cable_length, 1.2000000000000002);
  const ScenarioOverlay::Values bad = {{"payload.mass", "-1"}};
  std::string from_tree, from_text;
  try {
    overlay.Parse(bad, 7, "sweep", "flight");
  } catch (const ConfigError& e) {
    from_tree = e.what();
  }
  try {
    ParseScenario(overlay.Text(bad, 7, "sweep"), "flight", "dir");
  } catch (const ConfigError& e) {
    from_text = e.what();
  }
  EXPECT_THAT(from_text, HasSubstr("payload.mass"));
  EXPECT_EQ(from_tree, from_text);
}

TEST(ScenarioOverlayTest, RejectsKeysThroughValuesAndWholeSections) {
  EXPECT_THAT(ErrorOf({{"payload.mass.x", "1"}}),
              HasSubstr("sweep.yaml (overrides): key 'payload.mass.x': 'payload.mass' is a value"));
  EXPECT_THAT(ErrorOf({{"payload", "1"}}), HasSubstr("is a section of the scenario"));
  EXPECT_EQ(ErrorOf({{"payload.mass", "1"}}), "");
}

TEST(ScenarioOverlayTest, MalformedScenarioNamesTheFile) {
  try {
    ScenarioOverlay("payload: {mass: [1\n", "dir/s.yaml", {}, "sweep");
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("dir/s.yaml: malformed YAML at line"));
  }
}

// Found by the fuzzer (simulate): keys with control characters, in the --set key or inside a
// mapping given as its value, were written back escaped into a text that no longer parsed.
TEST(ScenarioOverlayTest, RefusesUnprintableKeysInSets) {
  try {
    ParseSetArguments({"pay\x01load.mass=1"});
    ADD_FAILURE() << "a control character in a --set key was accepted";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("--set 'pay\\x01load.mass=1': expected KEY=VALUE with KEY "
                                    "a dotted name of printable characters"));
  }
  EXPECT_THROW(ParseSetArguments({"payload..mass=1"}), ConfigError);
  std::string long_key(129, 'k');
  long_key.append("=1");
  EXPECT_THROW(ParseSetArguments({long_key}), ConfigError);
  const std::string map_value = "wind={mean: [1, 0, 0], \"a\\x13b\": 2}";
  try {
    ScenarioOverlay(kScenario, "dir/s.yaml", ParseSetArguments({map_value}), "--set");
    ADD_FAILURE() << "a control character in a key of a --set mapping was accepted";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("--set: line"));
    EXPECT_THAT(e.what(), HasSubstr("got a control character"));
  }
}

// `slung simulate DIR --set …` once read a directory as an empty scenario and flew the defaults.
TEST(ScenarioOverlayTest, RefusesADirectoryWithSets) {
  const std::string dir = ::testing::TempDir() + "/overlay-directory";
  std::filesystem::create_directories(dir);
  try {
    LoadScenarioWithSets(dir, {"payload.mass=0.5"});
    ADD_FAILURE() << "a directory was read as a scenario";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr(dir + ": is a directory"));
  }
}

// The message of a bad file or --set names where the fault is: the file's own line (not one of
// the merged text), or the --set argument with the bad byte escaped.
TEST(ScenarioOverlayTest, InvalidUtf8AndDuplicatesNameTheirOwnSource) {
  const auto error = [](const std::string& text, const std::vector<std::string>& sets) {
    try {
      ScenarioOverlay(text, "dir/s.yaml", ParseSetArguments(sets), "--set");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string three_lines = "payload: {mass: 0.5}\nsimulation: {duration: 4}\nname: ok\n";
  EXPECT_EQ(error(three_lines, {"name=caf\xc3\xa9"}), "");  // é in UTF-8 is fine
  EXPECT_EQ(error(three_lines, {"name=caf\xe9"}),
            "--set 'name=caf\\xE9': invalid UTF-8 (byte 9 of the argument); pass the value as "
            "UTF-8 text");
  EXPECT_EQ(error("a: 1\nb: 2\nname: \"caf\xe9\"\n", {"payload.mass=1"}),
            "dir/s.yaml: line 3: invalid UTF-8 (byte 21); save the file as UTF-8");
  EXPECT_THAT(error("payload: {mass: 0.5}\n\n\npayload: {mass: 1}\n", {"name=x"}),
              HasSubstr("dir/s.yaml: line 4: key 'payload' given twice"));
}

}  // namespace
}  // namespace slung
