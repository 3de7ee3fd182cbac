// Sweep files: strict validation, counter-based sampling statistics, grid enumeration.
#include "config/sweep_config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "campaigns/sweep_campaign.h"
#include "config/config_error.h"
#include "tests/common/scratch_directory.h"

namespace slung {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class SweepConfigTest : public slung::test::ScratchDirectoryTest {
 protected:
  void SetUp() override {
    ScratchDirectoryTest::SetUp();
    std::ofstream(dir_ / "scenario.yaml") << "payload: {mass: 0.5}\nsimulation: {duration: 1}\n";
  }

  SweepConfig Parse(const std::string& yaml) {
    return ParseSweepConfig("scenario: scenario.yaml\n" + yaml, "sweep.yaml", dir_.string());
  }
  // The ConfigError message of parsing `yaml`.
  std::string Error(const std::string& yaml) {
    try {
      Parse(yaml);
    } catch (const ConfigError& e) {
      return e.what();
    }
    ADD_FAILURE() << "no ConfigError for:\n" << yaml;
    return "";
  }
};

TEST(SweepRandomTest, SplitMix64MatchesTheReferenceGenerator) {
  // Vigna's splitmix64.c from state 0: the first output is 0xe220a8397b1dcdaf; the second
  // (state advanced by the golden gamma once more) is 0x6e789e6aa1b965f4.
  EXPECT_EQ(SplitMix64(0), 0xe220a8397b1dcdafull);
  EXPECT_EQ(SplitMix64(0x9E3779B97F4A7C15ull), 0x6e789e6aa1b965f4ull);
}

TEST(SweepRandomTest, UniformDrawsHaveTheMomentsOfU01AndAreUncorrelated) {
  constexpr int kN = 200000;
  double sum = 0, sum2 = 0, cross = 0, sum_other = 0, sum_other2 = 0;
  double lo = 1, hi = 0;
  for (int i = 0; i < kN; ++i) {
    const double u = SweepUniform(7, i, 0, 0);
    const double v = SweepUniform(7, i, 1, 0);  // another parameter of the same flight
    lo = std::min(lo, u);
    hi = std::max(hi, u);
    sum += u;
    sum2 += u * u;
    sum_other += v;
    sum_other2 += v * v;
    cross += u * v;
  }
  EXPECT_GT(lo, 0.0);
  EXPECT_LT(hi, 1.0);
  const double mean = sum / kN;
  const double var = sum2 / kN - mean * mean;
  // Standard errors: sqrt(1/12 / N) = 6.5e-4 for the mean, sqrt(1/180 / N) = 1.7e-4 for the
  // variance (fourth central moment of U(0,1) is 1/80); 5 sigma.
  EXPECT_NEAR(mean, 0.5, 5 * 6.5e-4);
  EXPECT_NEAR(var, 1.0 / 12.0, 5 * 1.7e-4);
  const double mean_v = sum_other / kN;
  const double cov = cross / kN - mean * mean_v;
  const double r = cov / std::sqrt(var * (sum_other2 / kN - mean_v * mean_v));
  EXPECT_LT(std::abs(r), 5.0 / std::sqrt(kN));  // null-hypothesis sd of r is 1/sqrt(N)
  // A different campaign seed gives a different stream.
  EXPECT_NE(SweepUniform(7, 3, 0, 0), SweepUniform(8, 3, 0, 0));
  EXPECT_NE(SweepFlightSeed(7, 3), SweepFlightSeed(7, 4));
}

TEST_F(SweepConfigTest, MonteCarloSamplesFollowTheirDistributions) {
  const SweepCampaign campaign(Parse(R"(
seed: 11
flights: 20000
parameters:
  - key: payload.mass
    uniform: {min: 0.2, max: 1.4}
  - key: vehicle.cable_length
    normal: {mean: 1.0, std: 0.05}
  - key: controller.initial_mass_estimate
    log_uniform: {min: 0.01, max: 1.0}
  - key: simulation.integrator
    choice: [cvode_adams, cvode_bdf, rk4]
)"));
  const int n = campaign.flight_count();
  double su = 0, suu = 0, sn = 0, snn = 0, sl = 0, sll = 0;
  std::map<std::string, int> counts;
  for (int i = 0; i < n; ++i) {
    const std::vector<SweepValue> v = campaign.ParameterValues(i);
    ASSERT_GE(v[0].number, 0.2);
    ASSERT_LE(v[0].number, 1.4);
    su += v[0].number;
    suu += v[0].number * v[0].number;
    sn += v[1].number;
    snn += v[1].number * v[1].number;
    const double l = std::log(v[2].number);  // uniform on [ln 0.01, ln 1]
    sl += l;
    sll += l * l;
    ++counts[v[3].text];
  }
  const double mu = su / n, vu = suu / n - mu * mu;
  // U(0.2, 1.4): mean 0.8, variance 1.2^2 / 12 = 0.12; standard error of the mean
  // sqrt(0.12 / n) = 2.4e-3.
  EXPECT_NEAR(mu, 0.8, 5 * 2.45e-3);
  EXPECT_NEAR(vu, 0.12, 0.12 * 5 * std::sqrt(0.8 / n));  // relative se sqrt((9/5 - 1) / n)
  const double mn = sn / n, sd = std::sqrt(snn / n - mn * mn);
  EXPECT_NEAR(mn, 1.0, 5 * 0.05 / std::sqrt(n));
  EXPECT_NEAR(sd, 0.05, 5 * 0.05 / std::sqrt(2.0 * n));  // se of s: sigma / sqrt(2n)
  const double a = std::log(0.01), ml = sl / n, vl = sll / n - ml * ml;
  EXPECT_NEAR(ml, a / 2, 5 * std::sqrt(a * a / 12 / n));
  EXPECT_NEAR(vl, a * a / 12, a * a / 12 * 5 * std::sqrt(0.8 / n));
  // Choice: each of 3 words with probability 1/3; chi-square with 2 degrees of freedom has
  // P(> 13.82) = 0.001.
  ASSERT_EQ(counts.size(), 3u);
  double chi2 = 0;
  for (const auto& [word, c] : counts) chi2 += (c - n / 3.0) * (c - n / 3.0) / (n / 3.0);
  EXPECT_LT(chi2, 13.82);
}

TEST_F(SweepConfigTest, GridEnumeratesEveryCombinationRepeatsTimesFirstParameterSlowest) {
  const SweepCampaign campaign(Parse(R"(
mode: grid
repeats: 2
parameters:
  - key: payload.mass
    values: [0.3, 0.6, 0.9]
  - key: controller.initial_mass_estimate
    linspace: {min: 0, max: 0.5, count: 2}
)"));
  ASSERT_EQ(campaign.flight_count(), 12);
  std::map<std::pair<double, double>, int> seen;
  for (int i = 0; i < 12; ++i) {
    const std::vector<SweepValue> v = campaign.ParameterValues(i);
    ++seen[{v[0].number, v[1].number}];
    const int point = i / 2;
    EXPECT_EQ(v[0].number, (std::vector<double>{0.3, 0.6, 0.9})[point / 2]) << i;
    EXPECT_EQ(v[1].number, point % 2 == 0 ? 0.0 : 0.5) << i;
  }
  EXPECT_EQ(seen.size(), 6u);
  for (const auto& [combination, count] : seen) EXPECT_EQ(count, 2);
  // Repeats of a point fly with different seeds.
  EXPECT_NE(campaign.FlightScenario(0).seed, campaign.FlightScenario(1).seed);
  EXPECT_THROW(campaign.ParameterValues(12), std::out_of_range);
}

TEST_F(SweepConfigTest, LinspaceHasExactEndpointsAndEvenSteps) {
  const SweepConfig c = Parse(R"(
mode: grid
parameters:
  - key: payload.mass
    linspace: {min: 0.1, max: 0.7, count: 7}
)");
  ASSERT_EQ(c.parameters[0].values.size(), 7u);
  EXPECT_EQ(c.parameters[0].values.front().number, 0.1);
  EXPECT_EQ(c.parameters[0].values.back().number, 0.7);
  for (int k = 0; k < 7; ++k) EXPECT_NEAR(c.parameters[0].values[k].number, 0.1 + 0.1 * k, 1e-15);
}

TEST_F(SweepConfigTest, BadFilesNameTheFileTheKeyAndWhatWasExpected) {
  EXPECT_THAT(Error("flights: 3\nparamters: []\n"),
              HasSubstr("sweep.yaml: key 'paramters': unknown key; did you mean 'parameters'?"));
  EXPECT_THAT(Error("parameters: []\n"), HasSubstr("key 'flights': missing"));
  EXPECT_THAT(Error("flights: 0\n"), HasSubstr("key 'flights'"));
  EXPECT_THAT(Error("flights: 3\nseed: -4\n"), HasSubstr("key 'seed': expected an integer"));
  EXPECT_THAT(Error("flights: 3\nmode: montecarlo\n"), HasSubstr("key 'mode'"));
  EXPECT_THAT(Error("flights: 3\nparameters:\n  - key: payload.mass\n    values: [1]\n"),
              HasSubstr("key 'parameters[0].values': not available in mode monte_carlo"));
  EXPECT_THAT(Error("mode: grid\nparameters:\n  - key: payload.mass\n    uniform: {min: 0, "
                    "max: 1}\n"),
              HasSubstr("not available in mode grid"));
  EXPECT_THAT(Error("flights: 3\nparameters:\n  - key: payload.mass\n    uniform: {min: 2, "
                    "max: 1}\n"),
              HasSubstr("key 'parameters[0].uniform.max'"));
  EXPECT_THAT(Error("flights: 3\nparameters:\n  - key: payload.mass\n    normal: {mean: 1, "
                    "std: -1}\n"),
              HasSubstr("key 'parameters[0].normal.std'"));
  EXPECT_THAT(Error("flights: 3\nparameters:\n  - key: payload.mass\n"),
              HasSubstr("expected exactly one of uniform, log_uniform, normal, choice"));
  EXPECT_THAT(Error("flights: 3\nparameters:\n  - key: seed\n    uniform: {min: 0, max: 1}\n"),
              HasSubstr("seed is set per flight"));
  EXPECT_THAT(Error("flights: 3\nmetrics: [position_iea]\n"),
              HasSubstr("did you mean 'position_iae'?"));
  EXPECT_THAT(Error("flights: 3\nmetrics: [peak_swing]\nfailure: {position_iae: 1}\n"),
              HasSubstr("key 'failure.position_iae': the metric must also be listed"));
  EXPECT_THAT(Error("mode: grid\nflights: 3\nparameters:\n  - key: payload.mass\n    values: "
                    "[1]\n"),
              HasSubstr("key 'flights': not used with mode: grid"));
  try {
    ParseSweepConfig("flights: 2\nscenario: missing.yaml\n", "sweep.yaml", dir_.string());
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("sweep.yaml: key 'scenario': cannot open"));
  }
}

TEST_F(SweepConfigTest, HashCoversTheSweepAndTheScenario) {
  const std::string hash = Parse("flights: 3\n").hash;
  EXPECT_EQ(hash, Parse("flights: 3\n").hash);
  EXPECT_NE(hash, Parse("flights: 4\n").hash);
  std::ofstream(dir_ / "scenario.yaml") << "payload: {mass: 0.6}\n";
  EXPECT_NE(hash, Parse("flights: 3\n").hash);
}

}  // namespace
}  // namespace slung
