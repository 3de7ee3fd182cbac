#include "reports/real_conditions_report.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "config/config_error.h"
#include "slung_source_paths.h"

namespace slung {
namespace {

using ::testing::HasSubstr;

std::vector<std::string> ExampleFiles() {
  std::vector<std::string> files;
  for (const std::string& name : RealConditionsExampleNames()) {
    files.push_back(std::string(SLUNG_SOURCE_DIR) + "/examples/scenarios/" + name + ".yaml");
  }
  return files;
}

TEST(RealConditionsReportTest, EveryExampleFliesAndHasARow) {
  const std::vector<RealConditionsFlight> flights = RunRealConditions(ExampleFiles(), 2);
  ASSERT_EQ(flights.size(), 8u);
  for (const RealConditionsFlight& f : flights) EXPECT_EQ(f.failure, "") << f.file;
  const ReportSection section = RealConditionsSection(flights, ::testing::TempDir(), false);
  EXPECT_TRUE(section.figures.empty());
  for (const std::string& name : RealConditionsExampleNames()) {
    EXPECT_THAT(section.markdown, HasSubstr("| `" + name + "` |"));
  }
  EXPECT_THAT(section.markdown, HasSubstr("Dryden σ = (1.50, 1.50, 0.77) m/s"));
  EXPECT_THAT(section.markdown, HasSubstr("rotors ≤ 6.0 N each (T/W 1.11)"));
  EXPECT_THAT(section.markdown, HasSubstr("0.20 kg → 1.00 kg at 10 s → 0.20 kg at 25 s"));
  EXPECT_THAT(section.markdown, HasSubstr("sensors at 200 Hz"));
  // The heavy flight's peak thrust is reported against the rotors' total limit.
  EXPECT_THAT(section.markdown, HasSubstr(" of 24.0 |"));
  // The flights with a slack cable have a row in the cable-events table, the others none.
  const std::string events = section.markdown.substr(section.markdown.find("Cable events"));
  for (const char* name : {"fast-descent-slack", "pickup-from-ground", "gust-slack"}) {
    EXPECT_THAT(events, HasSubstr(std::string("| `") + name + "` | "));
  }
  EXPECT_THAT(events, ::testing::Not(HasSubstr("| `gusty-wind` |")));
  EXPECT_THAT(section.markdown, HasSubstr("released at 12 s (hook 0.05 kg)"));
}

TEST(RealConditionsReportTest, SameTextWhateverTheThreadCount) {
  const std::vector<std::string> files = ExampleFiles();
  const std::string one =
      RealConditionsSection(RunRealConditions(files, 1), ::testing::TempDir(), false).markdown;
  const std::string two =
      RealConditionsSection(RunRealConditions(files, 2), ::testing::TempDir(), false).markdown;
  EXPECT_EQ(one, two);
}

TEST(RealConditionsReportTest, AFailedFlightIsARowWithItsTimeAndBadInputStopsEarly) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "conditions";
  std::filesystem::create_directories(dir);
  const std::string failing = (dir / "hopeless.yaml").string();
  // A step limit CVODE cannot meet: a numerical failure, reported with its time.
  std::ofstream(failing) << "name: hopeless\nsimulation: {max_steps: 1, relative_tolerance: "
                            "1e-12, absolute_tolerance: 1e-14}\n";
  const std::vector<RealConditionsFlight> flights = RunRealConditions({failing}, 1);
  ASSERT_EQ(flights.size(), 1u);
  EXPECT_THAT(flights[0].failure, HasSubstr("t = "));
  const ReportSection section = RealConditionsSection(flights, dir.string(), false);
  EXPECT_THAT(section.markdown, HasSubstr("| `hopeless` |"));
  EXPECT_THAT(section.markdown, HasSubstr("failed: "));

  const std::string bad = (dir / "bad.yaml").string();
  std::ofstream(bad) << "rotors: {max_thrust: -1}\n";
  EXPECT_THROW(RunRealConditions({failing, bad}, 1), ConfigError);
}

TEST(RealConditionsReportTest, SkippedSectionStatesWhy) {
  const ReportSection section = SkippedRealConditionsSection("no scenarios here");
  EXPECT_EQ(section.title, "Beyond the paper: real flight conditions");
  EXPECT_EQ(section.markdown, "Skipped: no scenarios here.\n");
  EXPECT_TRUE(section.figures.empty());
}

}  // namespace
}  // namespace slung
