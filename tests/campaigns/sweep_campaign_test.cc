// SweepCampaign: validation at start, per-flight scenarios, statuses, thread independence.
#include "campaigns/sweep_campaign.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "config/config_error.h"
#include "tests/common/scratch_directory.h"

namespace slung {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class SweepCampaignTest : public slung::test::ScratchDirectoryTest {
 protected:
  void SetUp() override {
    ScratchDirectoryTest::SetUp();
    // Short flights keep the test fast; the set point is the paper's.
    std::ofstream(dir_ / "scenario.yaml")
        << "payload: {mass: 0.5}\ntrajectory: {type: set_point, position: [1, 1, 1]}\n"
           "simulation: {duration: 2}\n";
  }

  SweepCampaign Make(const std::string& yaml) {
    return SweepCampaign(
        ParseSweepConfig("scenario: scenario.yaml\n" + yaml, "sweep.yaml", dir_.string()));
  }
  std::string Error(const std::string& yaml) {
    try {
      Make(yaml);
    } catch (const ConfigError& e) {
      return e.what();
    }
    ADD_FAILURE() << "no ConfigError for:\n" << yaml;
    return "";
  }
};

TEST_F(SweepCampaignTest, UnknownOrMisspeltScenarioKeyIsRefusedAtStart) {
  const std::string e = Error(
      "flights: 1000\nparameters:\n  - key: payload.mas\n    uniform: "
      "{min: 0.2, max: 1}\n");
  EXPECT_THAT(e, HasSubstr("sweep.yaml: key 'parameters[0].key' (payload.mas = 0.2)"));
  EXPECT_THAT(e, HasSubstr("did you mean 'payload.mass'?"));
  EXPECT_THAT(Error("flights: 5\nparameters:\n  - key: vehicle.cable_lenght\n    choice: [1]\n"),
              HasSubstr("did you mean 'vehicle.cable_length'?"));
  EXPECT_THAT(Error("flights: 5\noverrides: {simulation.durtion: 3}\n"),
              HasSubstr("did you mean 'simulation.duration'?"));
}

TEST_F(SweepCampaignTest, RepresentativeValuesOutOfRangeAreRefusedAtStart) {
  // The lower end of the uniform range is a negative mass.
  EXPECT_THAT(Error("flights: 5\nparameters:\n  - key: payload.mass\n    uniform: {min: -0.1, "
                    "max: 1}\n"),
              HasSubstr("(payload.mass = -0.1): the scenario rejects it"));
  // Every grid value is checked, not just the first.
  EXPECT_THAT(Error("mode: grid\nparameters:\n  - key: payload.mass\n    values: [0.5, 1, "
                    "-2]\n"),
              HasSubstr("(payload.mass = -2)"));
  EXPECT_THAT(Error("flights: 5\nparameters:\n  - key: controller.gain_schedule\n    choice: "
                    "[paper, no-such-file.yaml]\n"),
              HasSubstr("controller.gain_schedule = no-such-file.yaml"));
}

TEST_F(SweepCampaignTest, KeysMustNameValuesNotSections) {
  EXPECT_THAT(Error("flights: 5\nparameters:\n  - key: payload\n    uniform: {min: 0, max: "
                    "1}\n"),
              HasSubstr("is a section of the scenario"));
  EXPECT_THAT(Error("flights: 5\nparameters:\n  - key: payload.mass.kg\n    uniform: {min: 0, "
                    "max: 1}\n"),
              HasSubstr("'payload.mass' is a value in the scenario"));
}

TEST_F(SweepCampaignTest, FlightScenarioCarriesTheSampledValuesExactlyAndItsSeed) {
  const std::string yaml = R"(
seed: 5
flights: 20
overrides: {vehicle.gravity: 9.8, wind.mean: [1, 0, 0]}
parameters:
  - key: payload.mass
    uniform: {min: 0.2, max: 1.2}
  - key: initial_state.position
    choice: [[0, 0, 0], [0.5, -0.5, 0.25]]
  - key: wind.turbulence.sigma
    uniform: {min: 0, max: 2}
    broadcast: 3
)";
  const SweepCampaign c = Make(yaml);
  for (int i = 0; i < 20; ++i) {
    const std::vector<SweepValue> v = c.ParameterValues(i);
    const Scenario s = c.FlightScenario(i);
    EXPECT_EQ(s.vehicle.payload_mass, v[0].number);  // exact: written with 17 digits
    EXPECT_EQ(s.vehicle.gravity, 9.8);
    EXPECT_EQ(s.seed, SweepFlightSeed(5, i));
    ASSERT_TRUE(v[1].is_list);
    const bool origin = v[1].text == "[0, 0, 0]";
    EXPECT_EQ(s.initial_position.x(), origin ? 0.0 : 0.5) << v[1].text;
    EXPECT_EQ(s.initial_position.z(), origin ? 0.0 : 0.25) << v[1].text;
    ASSERT_TRUE(s.wind.enabled);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(s.wind.dryden.sigma[k], v[2].number);
  }
  // The same index gives the same scenario text in another campaign built from the same file
  // (another process resuming it), after other flights' texts were made, and read back it is
  // the flight's scenario.
  const SweepCampaign again = Make(yaml);
  EXPECT_EQ(again.ScenarioText(3), c.ScenarioText(3));
  EXPECT_EQ(again.ScenarioText(7), c.ScenarioText(7));
  EXPECT_NE(c.ScenarioText(7), c.ScenarioText(8));
  nlohmann::json read = ScenarioToJson(ParseScenario(c.ScenarioText(7), "f7", dir_.string()));
  nlohmann::json flown = ScenarioToJson(c.FlightScenario(7));
  read.erase("name");  // from the source name
  flown.erase("name");
  EXPECT_EQ(read, flown);
}

TEST_F(SweepCampaignTest, EachFlightGetsAStatus) {
  // A normal mass with mean 0.5 and std 1 is negative for about 31 % of the flights: those
  // are "invalid" rows, the others fly.
  const SweepCampaign mc = Make(R"(
flights: 16
parameters:
  - key: payload.mass
    normal: {mean: 0.5, std: 1}
metrics: [position_iae, peak_swing, final_mass_estimate]
)");
  int invalid = 0, ok = 0;
  for (int i = 0; i < mc.flight_count(); ++i) {
    const SweepFlight f = mc.Fly(i);
    const double mass = mc.ParameterValues(i)[0].number;
    if (mass <= 0) {
      ++invalid;
      EXPECT_EQ(f.status, "invalid");
      EXPECT_THAT(f.reason, HasSubstr("payload.mass"));
      EXPECT_TRUE(std::isnan(f.metrics[0]));
    } else {
      ++ok;
      EXPECT_EQ(f.status, "ok") << f.reason;
      EXPECT_EQ(f.reason, "");
      EXPECT_GT(f.metrics[0], 0.0);  // a 2 s flight towards [1, 1, 1] has a tracking error
      EXPECT_GE(f.metrics[1], 0.0);
      EXPECT_TRUE(std::isfinite(f.metrics[2]));
    }
  }
  EXPECT_GT(invalid, 0);
  EXPECT_GT(ok, 0);

  // One CVODE step between outputs: a numerical failure, reported with the simulated time.
  const SweepFlight failed = Make("flights: 1\noverrides: {simulation.max_steps: 1}\n").Fly(0);
  EXPECT_EQ(failed.status, "failed");
  EXPECT_THAT(failed.reason, HasSubstr("simulation failed at t ="));

  // Failure limits: a limit below any reachable IAE fails every flight that flew.
  const SweepFlight over =
      Make("flights: 1\nmetrics: [position_iae]\nfailure: {position_iae: 1e-9}\n").Fly(0);
  EXPECT_EQ(over.status, "threshold");
  EXPECT_THAT(over.reason, HasSubstr("position_iae"));
  EXPECT_GT(over.metrics[0], 1e-9);
}

TEST_F(SweepCampaignTest, ResultsDoNotDependOnTheThreadCount) {
  const SweepCampaign c = Make(R"(
seed: 3
flights: 9
overrides: {wind.turbulence.sigma: [0.5, 0.5, 0.2]}
parameters:
  - key: payload.mass
    uniform: {min: 0.3, max: 1.0}
)");
  const std::vector<int> indices = {8, 0, 3, 5, 1, 2, 7, 6, 4};
  int calls = 0;
  const std::vector<SweepFlight> one =
      FlySweepFlights(c, indices, 1, [&](const SweepFlight&) { ++calls; });
  const std::vector<SweepFlight> three = FlySweepFlights(c, indices, 3, nullptr);
  EXPECT_EQ(calls, 9);
  ASSERT_EQ(one.size(), 9u);
  ASSERT_EQ(three.size(), 9u);
  for (size_t k = 0; k < indices.size(); ++k) {
    EXPECT_EQ(one[k].index, indices[k]);  // in the order asked
    EXPECT_TRUE(one[k] == three[k]) << "flight " << indices[k];
    EXPECT_EQ(one[k].status, "ok") << one[k].reason;
  }
  // A flight flown alone, outside any pool, gives the same row.
  EXPECT_TRUE(c.Fly(5) == one[3]);
}

TEST_F(SweepCampaignTest, RepeatsOfAGridPointFlyTheirOwnTurbulence) {
  const SweepCampaign c = Make(R"(
mode: grid
repeats: 3
overrides: {wind.turbulence.sigma: [1, 1, 0.5]}
parameters:
  - key: payload.mass
    values: [0.5]
metrics: [position_iae]
)");
  const SweepFlight a = c.Fly(0), b = c.Fly(1), d = c.Fly(2);
  ASSERT_EQ(a.status, "ok") << a.reason;
  // Same parameters, different seeds: the turbulence, hence the error integral, differs.
  EXPECT_NE(a.metrics[0], b.metrics[0]);
  EXPECT_NE(b.metrics[0], d.metrics[0]);
  EXPECT_TRUE(c.Fly(1) == b);
}

TEST_F(SweepCampaignTest, StopEndsTheCampaignBetweenFlights) {
  const SweepCampaign c = Make("flights: 10\n");
  int done = 0;
  const std::vector<SweepFlight> flown = FlySweepFlights(
      c, {0, 1, 2, 3, 4, 5, 6, 7, 8, 9}, 1, [&](const SweepFlight&) { ++done; },
      [&] { return done >= 3; });
  ASSERT_EQ(flown.size(), 3u);
  EXPECT_EQ(flown[2].index, 2);
}

}  // namespace
}  // namespace slung
