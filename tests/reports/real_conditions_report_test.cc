#include "reports/real_conditions_report.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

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

// ∫|e| dt of the piecewise-linear e through the samples, split where e changes sign.
double AbsIntegral(const TimeSeries& log, const std::string& value, const std::string& reference) {
  double sum = 0.0;
  for (int k = 1; k < log.size(); ++k) {
    const int v = log.ColumnIndex(value), r = log.ColumnIndex(reference);
    const double e0 = log.value(k - 1, v) - log.value(k - 1, r);
    const double e1 = log.value(k, v) - log.value(k, r);
    const double dt = log.time(k) - log.time(k - 1);
    sum += (e0 * e1 >= 0.0) ? 0.5 * dt * std::abs(e0 + e1)
                            : 0.5 * dt * (e0 * e0 + e1 * e1) / (std::abs(e0) + std::abs(e1));
  }
  return sum;
}

// The numbers of a table row, in order ("1.234, 0.5 | 12.0 of 24.0 |" -> 1.234, 0.5, 12, 24).
std::vector<double> RowNumbers(const std::string& markdown, const std::string& name) {
  const size_t start = markdown.find("| `" + name + "` | ");
  EXPECT_NE(start, std::string::npos) << name;
  if (start == std::string::npos) return {};
  std::string row = markdown.substr(start, markdown.find('\n', start) - start);
  // Skip the name and the conditions cell, which has numbers of its own.
  for (int bars = 0; bars < 3; ++bars) row = row.substr(row.find('|') + 1);
  std::vector<double> numbers;
  for (size_t i = 0; i < row.size();) {
    if (std::isdigit(static_cast<unsigned char>(row[i])) || row[i] == '-') {
      size_t used = 0;
      numbers.push_back(std::stod(row.substr(i), &used));
      i += used;
    } else {
      ++i;
    }
  }
  return numbers;
}

// A row of the table against the flight's own log (the trajectory.csv columns), recomputed here
// without the metrics code: IAE per axis, final position error, peak cable angle, final m̂,
// peak produced thrust and the share of samples with a rotor clipped. Each shown number must
// equal the recomputed one to the digits shown.
void ExpectRowIsTheLog(const std::string& markdown, const RealConditionsFlight& f) {
  const TimeSeries& log = f.result.log;
  const int last = log.size() - 1;
  double peak_swing = 0.0, peak_thrust = 0.0, saturated = 0.0;
  for (int k = 0; k <= last; ++k) {
    const double a = log.value(k, log.ColumnIndex("alpha"));
    const double b = log.value(k, log.ColumnIndex("beta"));
    peak_swing = std::max(peak_swing, std::acos(std::cos(a) * std::cos(b)) * 180.0 / M_PI);
    peak_thrust = std::max(peak_thrust, log.value(k, log.ColumnIndex("thrust_produced")));
    saturated += log.value(k, log.ColumnIndex("rotor_saturated")) / (last + 1);
  }
  double final_error = 0.0;
  for (const char* axis : {"x", "y", "z"}) {
    const double e = log.value(last, log.ColumnIndex(axis)) -
                     log.value(last, log.ColumnIndex(std::string(axis) + "_d"));
    final_error += e * e;
  }
  // value, decimals shown
  std::vector<std::pair<double, int>> expected = {{AbsIntegral(log, "x", "x_d"), 3},
                                                  {AbsIntegral(log, "y", "y_d"), 3},
                                                  {AbsIntegral(log, "z", "z_d"), 3},
                                                  {std::sqrt(final_error), 4},
                                                  {peak_swing, 2},
                                                  {log.value(last, log.ColumnIndex("m_hat")), 3},
                                                  {f.scenario.final_payload_mass(), 3},
                                                  {peak_thrust, 1}};
  if (f.scenario.rotors.enabled)
    expected.push_back({4.0 * f.scenario.rotors.configuration.max_thrust, 1});
  expected.push_back({100.0 * saturated, 1});
  const std::vector<double> shown = RowNumbers(markdown, f.scenario.name);
  ASSERT_EQ(shown.size(), expected.size()) << f.scenario.name;
  for (size_t i = 0; i < shown.size(); ++i) {
    const double half_unit = 0.5 * std::pow(10.0, -expected[i].second);
    EXPECT_NEAR(shown[i], expected[i].first, half_unit * (1.0 + 1e-6) + 1e-12)
        << f.scenario.name << ", number " << i;
  }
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
  for (const RealConditionsFlight& f : flights) ExpectRowIsTheLog(section.markdown, f);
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
