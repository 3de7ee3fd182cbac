#include "config/gain_schedule_yaml.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "config/config_error.h"
#include "slung_source_paths.h"
#include "systems/controllers/knot_gain_schedule.h"
#include "systems/controllers/paper_gain_schedule.h"
#include "tests/common/table2.h"

namespace slung {
namespace {

using Interp = KnotGainSchedule::Interpolation;
using ::testing::HasSubstr;

using test::Table2;

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("slung_gs_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

TEST(GainScheduleYamlTest, RoundTripKnotsExactly) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 3.0);
  std::vector<GainKnot> knots(5);
  for (int i = 0; i < 5; ++i) {
    knots[i].mass = 0.1 * i + 0.01 * u(rng);
    PositionGainVector v;
    for (int c = 0; c < kNumPositionGains; ++c) v(c) = u(rng);
    knots[i].gains = GainsFromVector(v);
  }
  for (Interp interp : {Interp::kPiecewiseLinear, Interp::kMonotoneCubic}) {
    KnotGainSchedule s(knots, interp);
    const std::string path = TempPath("roundtrip.yaml");
    SaveGainSchedule(s, path);
    EXPECT_FALSE(std::filesystem::exists(path + ".tmp." + std::to_string(::getpid())));
    const auto loaded = LoadGainSchedule(path);
    const auto* k = dynamic_cast<const KnotGainSchedule*>(loaded.get());
    ASSERT_NE(k, nullptr);
    EXPECT_EQ(k->interpolation(), interp);
    ASSERT_EQ(k->knots().size(), knots.size());
    for (size_t i = 0; i < knots.size(); ++i) {
      EXPECT_EQ(k->knots()[i].mass, knots[i].mass);
      EXPECT_EQ(ToVector(k->knots()[i].gains), ToVector(knots[i].gains));
    }
    for (double m = -0.1; m < 0.6; m += 0.01) {
      EXPECT_EQ(ToVector(k->Evaluate(m)), ToVector(s.Evaluate(m)));
    }
    std::filesystem::remove(path);
  }
}

TEST(GainScheduleYamlTest, RoundTripPaper) {
  const std::string path = TempPath("paper.yaml");
  SaveGainSchedule(PaperGainSchedule(), path);
  const auto loaded = LoadGainSchedule(path);
  ASSERT_NE(dynamic_cast<const PaperGainSchedule*>(loaded.get()), nullptr);
  std::filesystem::remove(path);
}

TEST(GainScheduleYamlTest, ParsesHandWrittenFile) {
  const auto s = ParseGainSchedule(R"(
type: knots
interpolation: linear
knots:
  - {mass: 0.0, kpq: [1, 1, 6], kdq: [3, 3, 7], kpl: [0, 0], kdl: [0, 0], km: 0.3333333333333333}
  - mass: 1.0
    kpq: [1, 1, 6]
    kdq: [2.4, 2.4, 7]
    kpl: [3.2, 3.2]
    kdl: [2, 2]
    km: 0.3333333333333333
)");
  for (double m : {0.0, 0.5, 1.0}) {
    EXPECT_LT((ToVector(s->Evaluate(m)) - Table2(m)).norm(), 1e-15);
  }
}

void ExpectParseError(const std::string& yaml, const std::vector<std::string>& fragments) {
  try {
    ParseGainSchedule(yaml, "bad.yaml");
    ADD_FAILURE() << "no error for:\n" << yaml;
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_THAT(msg, HasSubstr("bad.yaml"));
    for (const std::string& f : fragments) EXPECT_THAT(msg, HasSubstr(f)) << yaml;
  }
}

TEST(GainScheduleYamlTest, BadYamlGivesClearErrors) {
  const std::string knot = "{mass: 0, kpq: [1,1,6], kdq: [3,3,7], kpl: [0,0], kdl: [0,0], km: 1}";
  ExpectParseError("type: [", {"malformed YAML at line 1"});
  ExpectParseError("interpolation: linear", {"type", "knots | paper"});
  ExpectParseError("type: spline", {"type", "spline"});
  ExpectParseError("type: paper\nextra: 1", {"extra", "unknown key"});
  ExpectParseError("type: knots", {"knots", "non-empty"});
  ExpectParseError("type: knots\ninterpolation: cubic\nknots: [" + knot + "]",
                   {"interpolation", "linear | monotone_cubic"});
  ExpectParseError(
      "type: knots\nknots: [{mass: 0, kpq: [1,1], kdq: [3,3,7], kpl: [0,0], kdl: [0,0], km: 1}]",
      {"knots[0].kpq", "3 finite numbers"});
  ExpectParseError(
      "type: knots\nknots: [{mass: 0, kpq: [1,1,x], kdq: [3,3,7], kpl: [0,0], kdl: [0,0], km: 1}]",
      {"knots[0].kpq[2]", "'x'"});
  ExpectParseError(
      "type: knots\nknots: [{mass: 0, kpq: [1,1,6], kdq: [3,-3,7], kpl: [0,0], kdl: [0,0], km: 1}]",
      {"knots[0].kdq[1]", ">= 0"});
  ExpectParseError("type: knots\nknots: [{mass: 0, kpq: [1,1,6], kdq: [3,3,7], kpl: [0,0], km: 1}]",
                   {"knots[0].kdl", "missing"});
  ExpectParseError(
      "type: knots\nknots: [{mass: -1, kpq: [1,1,6], kdq: [3,3,7], kpl: [0,0], kdl: [0,0], km: 1}]",
      {"knots[0].mass", ">= 0"});
  ExpectParseError("type: knots\nknots: [" + knot + ", " + knot + "]",
                   {"knots[1].mass", "strictly increasing"});
  ExpectParseError(
      "type: knots\nknots: [{mass: 0, kpq: [1,1,6], kdq: [3,3,7], kpl: [0,0], kdl: [0,0], km: 1, "
      "kx: 2}]",
      {"knots[0].kx", "unknown key"});
  ExpectParseError("type: knots\nknot: [" + knot + "]",
                   {"key 'knot': unknown key; did you mean 'knots'?"});
  ExpectParseError(
      "type: knots\nknots: [{mass: 0, kpq: [1,1,6], kdq: [3,3,7], kpl: [0,0], "
      "kdl: [0,0], kn: 1}]",
      {"key 'knots[0].kn': unknown key; did you mean 'knots[0].km'?"});
  ExpectParseError("type: knot", {"type", "did you mean 'knots'?"});
  ExpectParseError(
      "type: knots\nknots: [{mass: 0, kpq: [1,1,6], kdq: [3,3,7], kpl: [0,0], kdl: [0,0], km: "
      ".nan}]",
      {"knots[0].km"});
}

TEST(GainScheduleYamlTest, MissingFileNamesThePath) {
  try {
    LoadGainSchedule("/nonexistent/dir/gains.yaml");
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/dir/gains.yaml"));
  }
}

TEST(GainScheduleYamlTest, EmitsTheDesignedExampleByteForByte) {
  // examples/schedules/designed.yaml was written by `slung design` (SaveGainSchedule).
  const std::string path = std::string(SLUNG_SOURCE_DIR) + "/examples/schedules/designed.yaml";
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(EmitGainSchedule(*LoadGainSchedule(path)), text.str());
}

TEST(GainScheduleYamlTest, UnsupportedScheduleTypeIsRejectedOnSave) {
  struct Other final : GainSchedule {
    PositionGains Evaluate(double) const override { return {}; }
    std::unique_ptr<GainSchedule> Clone() const override { return std::make_unique<Other>(); }
    std::string description() const override { return "other"; }
  };
  EXPECT_THROW(EmitGainSchedule(Other()), std::invalid_argument);
}

}  // namespace
}  // namespace slung
