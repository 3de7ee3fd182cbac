// Campaign outputs: statistics against hand computations, CSV layout, summary counts.
#include "reports/sweep_report.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "common/atomic_file.h"
#include "tests/common/scratch_directory.h"

namespace slung {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(SweepStatisticsTest, PercentilesInterpolateBetweenOrderStatistics) {
  const std::vector<double> sorted = {1, 2, 3, 4, 5};
  // Type 7: rank (n - 1) p = 4 p.
  EXPECT_DOUBLE_EQ(Percentile(sorted, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(Percentile(sorted, 0.25), 2.0);
  EXPECT_DOUBLE_EQ(Percentile(sorted, 0.05), 1.2);
  EXPECT_DOUBLE_EQ(Percentile(sorted, 0.95), 4.8);
  EXPECT_DOUBLE_EQ(Percentile(sorted, 1.0), 5.0);
  EXPECT_DOUBLE_EQ(Percentile({7}, 0.3), 7.0);
  EXPECT_TRUE(std::isnan(Percentile({}, 0.5)));
}

TEST(SweepStatisticsTest, MomentsOverFiniteValuesAndNonFiniteCounted) {
  const SampleStatistics s = ComputeSampleStatistics({4, kInf, 2, kNaN, 6, 8});
  EXPECT_EQ(s.count, 4);
  EXPECT_EQ(s.non_finite, 2);
  EXPECT_DOUBLE_EQ(s.mean, 5.0);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(20.0 / 3.0));  // sum of squares 9+1+1+9 over n - 1
  EXPECT_DOUBLE_EQ(s.min, 2.0);
  EXPECT_DOUBLE_EQ(s.max, 8.0);
  EXPECT_DOUBLE_EQ(s.p50, 5.0);
  const SampleStatistics empty = ComputeSampleStatistics({kNaN});
  EXPECT_EQ(empty.count, 0);
  EXPECT_TRUE(std::isnan(empty.mean));
}

class SweepReportTest : public slung::test::ScratchDirectoryTest {
 protected:
  void SetUp() override {
    ScratchDirectoryTest::SetUp();
    std::ofstream(dir_ / "scenario.yaml") << "simulation: {duration: 1}\n";
  }
};

TEST_F(SweepReportTest, CsvAndSummaryFromGivenFlights) {
  const SweepCampaign campaign(ParseSweepConfig(R"(
scenario: scenario.yaml
mode: grid
parameters:
  - key: payload.mass
    values: [0.5, 1.0]
  - key: controller.gain_schedule
    values: [paper]
metrics: [position_iae, settling_time]
)",
                                                "grid.yaml", dir_.string()));
  auto flight = [](int i, const std::string& status, double a, double b) {
    SweepFlight f;
    f.index = i;
    f.seed = 10 + i;
    f.status = status;
    f.metrics = {a, b};
    if (status != "ok") f.reason = "because, \"of\" this";
    return f;
  };
  // Given out of order: the output is sorted by index.
  const std::vector<SweepFlight> flights = {flight(1, "failed", kNaN, kNaN),
                                            flight(0, "ok", 0.25, kInf)};
  const SweepOutputFiles files = WriteSweepOutputs(campaign, flights, dir_.string(), false);
  EXPECT_EQ(ReadFile(files.csv),
            "index,seed,status,payload.mass,controller.gain_schedule,position_iae,settling_time,"
            "reason\n"
            "0,10,ok,0.5,paper,0.25,inf,\n"
            "1,11,failed,1,paper,nan,nan,\"because, \"\"of\"\" this\"\n");
  const nlohmann::json s = nlohmann::json::parse(ReadFile(files.summary_json));
  EXPECT_EQ(s["counts"]["ok"], 1);
  EXPECT_EQ(s["counts"]["failed"], 1);
  EXPECT_DOUBLE_EQ(s["failure_rate"].get<double>(), 0.5);
  EXPECT_EQ(s["metrics"]["position_iae"]["count"], 1);
  EXPECT_EQ(s["metrics"]["settling_time"]["non_finite"], 1);
  EXPECT_EQ(s["by_parameter"][0]["key"], "payload.mass");
  EXPECT_EQ(s["by_parameter"][0]["values"][1]["failed"], 1);
  EXPECT_THAT(ReadFile(files.summary_md), HasSubstr("| failed | 1 |"));
  // Each index exactly once, or nothing is written.
  EXPECT_THROW(WriteSweepOutputs(campaign, {flights[0]}, dir_.string(), false), std::logic_error);
}

}  // namespace
}  // namespace slung
