// Real flight conditions in scenario files (rotors:, wind:, seed): parsing, and what the
// closed loop of scenario/closed_loop.cc does with them, checked against independent facts
// (exact mixer inversion, the drag law, static equilibrium of the payload in a steady wind).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/time_series_math.h"
#include "scenario/closed_loop.h"
#include "scenario/config_reader.h"
#include "scenario/scenario.h"
#include "scenario/scenario_runner.h"
#include "systems/disturbances/drag_disturbance.h"

namespace slung {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

Scenario Parse(const std::string& yaml) { return ParseScenario(yaml, "real.yaml"); }

TEST(RealConditionsTest, OffByDefaultSoThePapersCasesStayAsPrinted) {
  const Scenario s = Parse("");
  EXPECT_FALSE(s.rotors.enabled);
  EXPECT_FALSE(s.wind.enabled);
  const nlohmann::json j = ScenarioToJson(s);
  EXPECT_FALSE(j.contains("rotors"));
  EXPECT_FALSE(j.contains("wind"));
  ClosedLoop loop = BuildClosedLoop(s);
  EXPECT_EQ(loop.rotors, nullptr);
  EXPECT_THROW(loop.diagram->GetSubsystemByName("wind"), std::exception);
}

TEST(RealConditionsTest, KeysReadBackToThemselves) {
  const Scenario s = Parse(R"(
seed: 18446744073709551615
rotors: {frame: plus, max_thrust: 7.5, min_thrust: 0.2, time_constant: 0.03}
wind:
  mean: [2, 1, 0]
  turbulence: {sigma: [1, 1, 0.5], scale_length: [30, 30, 5]}
  gusts: [{start: 3, duration: 1.5, amplitude: 2, direction: [0, 2, 0]}]
  payload_drag: {enabled: true, mu2: 0.02}
)");
  EXPECT_EQ(s.seed, 18446744073709551615ull);
  EXPECT_EQ(s.rotors.configuration.frame, RotorConfiguration::Frame::kPlus);
  EXPECT_EQ(s.rotors.configuration.max_thrust, 7.5);
  EXPECT_DOUBLE_EQ(s.wind.dryden.airspeed, std::sqrt(5.0));  // default: the mean wind speed
  ASSERT_EQ(s.wind.gusts.size(), 1u);
  EXPECT_EQ(s.wind.gusts[0].direction, Eigen::Vector3d(0, 1, 0));  // normalised
  const nlohmann::json resolved = ScenarioToJson(s);
  EXPECT_NEAR(resolved["rotors"]["thrust_to_weight"].get<double>(),
              4 * 7.5 / ((1.008 + 0.5) * 9.81), 1e-12);
  nlohmann::json yaml_friendly = resolved;
  yaml_friendly["controller"].erase("gain_schedule_description");
  yaml_friendly["rotors"].erase("thrust_to_weight");
  EXPECT_EQ(ScenarioToJson(ParseScenario(yaml_friendly.dump(), "resolved.json")), resolved);
}

TEST(RealConditionsTest, BadValuesNameTheKey) {
  EXPECT_THAT([] { Parse("rotors: {max_thrust: 5, min_thrust: 5}\n"); },
              ThrowsMessage<ConfigError>(HasSubstr("real.yaml: key 'rotors.min_thrust'")));
  EXPECT_THAT([] { Parse("rotors: {max_thust: 5}\n"); },
              ThrowsMessage<ConfigError>(HasSubstr("max_thrust")));  // the suggestion
  EXPECT_THAT([] { Parse("wind: {mean: [1, 0, 0]}\ndisturbance: {drag: {enabled: false}}\n"); },
              ThrowsMessage<ConfigError>(HasSubstr("key 'wind'")));
  EXPECT_THAT([] { Parse("wind: {turbulence: {sigma: [1, -1, 0]}}\n"); },
              ThrowsMessage<ConfigError>(HasSubstr("key 'wind.turbulence.sigma'")));
  EXPECT_THAT([] { Parse("wind: {gusts: [{start: 25}]}\n"); },
              ThrowsMessage<ConfigError>(HasSubstr("key 'wind.gusts'")));
  EXPECT_THAT([] { Parse("seed: -1\n"); },
              ThrowsMessage<ConfigError>(HasSubstr("key 'seed': expected an integer")));
  EXPECT_THAT([] { Parse("seed: 18446744073709551616\n"); },
              ThrowsMessage<ConfigError>(HasSubstr("key 'seed'")));
}

// Short hover-and-step flight used below.
constexpr const char* kShortFlight = R"(
payload: {mass: 0.5}
trajectory: {type: set_point, position: [0.5, -0.5, 0.5]}
simulation: {duration: 6, relative_tolerance: 1e-9, absolute_tolerance: 1e-11}
)";

TEST(RealConditionsTest, RotorsInsideTheirLimitsChangeNothing) {
  // The mixer inverts the wrench exactly inside the limits, so with limits never reached and
  // no lag the flight is the ideal-actuator flight.
  const Scenario ideal = Parse(kShortFlight);
  const Scenario rotors = Parse(std::string(kShortFlight) + "rotors: {max_thrust: 100}\n");
  const FlightResult a = RunScenario(ideal);
  const FlightResult b = RunScenario(rotors);
  ASSERT_EQ(a.log.size(), b.log.size());
  EXPECT_EQ(b.log.Column("rotor_saturated").maxCoeff(), 0.0);
  for (const char* channel : {"x", "y", "z", "alpha", "beta", "m_hat"}) {
    const Eigen::VectorXd d = a.log.Column(channel) - b.log.Column(channel);
    EXPECT_LT(d.cwiseAbs().maxCoeff(), 1e-6) << channel;
  }
  const Eigen::VectorXd produced = b.log.Column("thrust_produced") - b.log.Column("thrust");
  EXPECT_LT(produced.cwiseAbs().maxCoeff(), 1e-9);
}

TEST(RealConditionsTest, SaturatedRotorsLimitThrustAndFreezeTheEstimate) {
  const Scenario s = LoadScenario(std::string(SLUNG_SOURCE_DIR) +
                                  "/examples/scenarios/thrust-limited-heavy-payload.yaml");
  ASSERT_TRUE(s.rotors.enabled);
  const FlightResult r = RunScenario(s);
  const double max_total = 4 * s.rotors.configuration.max_thrust;
  EXPECT_LE(r.log.Column("thrust_produced").maxCoeff(), max_total + 1e-9);
  const Eigen::VectorXd saturated = r.log.Column("rotor_saturated");
  ASSERT_GT(saturated.sum(), 5) << "the climb should saturate the rotors";
  // While saturated the estimate is held: between two consecutive saturated samples m̂ can
  // only move if saturation lapsed in between, so nearly all such steps are exactly zero.
  const Eigen::VectorXd m_hat = r.log.Column("m_hat");
  int held = 0, pairs = 0;
  for (int k = 1; k < r.log.size(); ++k) {
    if (saturated[k - 1] > 0.5 && saturated[k] > 0.5) {
      ++pairs;
      if (m_hat[k] == m_hat[k - 1]) ++held;
    }
  }
  ASSERT_GT(pairs, 0);
  EXPECT_GE(held, 0.9 * pairs);
  // It still converges to the true mass once the rotors have margin again.
  EXPECT_NEAR(m_hat[r.log.size() - 1], 1.2, 0.02);
}

TEST(RealConditionsTest, SteadyWindDragAndPayloadEquilibrium) {
  // Hover in a steady 4 m/s wind: the logged drag is the drag law at the air-relative velocity,
  // and the payload settles where tension, gravity and its own drag balance:
  // −T n + F_l − m_p g e3 = 0, so tan β = F_l,x / (m_p g) with F_l,x = μ2,l |w| w.
  const Scenario s = Parse(R"(
payload: {mass: 0.5}
initial_state: {position: [0, 0, 1]}
trajectory: {type: set_point, position: [0, 0, 1]}
wind: {mean: [4, 0, 0], payload_drag: {enabled: true, mu2: 0.02}}
simulation: {duration: 40}
)");
  const FlightResult r = RunScenario(s);
  const int last = r.log.size() - 1;
  const Eigen::Vector3d w(4, 0, 0);
  EXPECT_EQ(r.log.value(last, r.log.ColumnIndex("wind_x")), 4.0);
  const Eigen::Vector3d v(r.log.value(last, r.log.ColumnIndex("vx")),
                          r.log.value(last, r.log.ColumnIndex("vy")),
                          r.log.value(last, r.log.ColumnIndex("vz")));
  DragParameters drag;  // the scenario's μ1, μ2 on the quadrotor
  const Eigen::Vector3d expected = DragDisturbance::Force(drag, v - w);
  EXPECT_NEAR(r.log.value(last, r.log.ColumnIndex("fe_x")), expected.x(), 1e-12);
  EXPECT_GT(expected.x(), 0.0);  // the wind pushes the vehicle downwind
  const double payload_drag = 0.02 * 4.0 * 4.0;
  const double beta = r.log.value(last, r.log.ColumnIndex("beta"));
  EXPECT_NEAR(std::tan(beta), payload_drag / (0.5 * 9.81), 0.02 * payload_drag / (0.5 * 9.81));
}

TEST(RealConditionsTest, TurbulenceIsReproduciblePerSeed) {
  const std::string base =
      std::string(kShortFlight) + "wind: {mean: [2, 0, 0], turbulence: {sigma: [1, 1, 0.5]}}\n";
  const FlightResult a = RunScenario(Parse(base + "seed: 3\n"));
  const FlightResult b = RunScenario(Parse(base + "seed: 3\n"));
  const FlightResult c = RunScenario(Parse(base + "seed: 4\n"));
  EXPECT_EQ(a.log.Column("wind_y"), b.log.Column("wind_y"));
  EXPECT_EQ(a.log.Column("x"), b.log.Column("x"));
  EXPECT_GT((a.log.Column("wind_y") - c.log.Column("wind_y")).cwiseAbs().maxCoeff(), 0.1);
}

}  // namespace
}  // namespace slung
