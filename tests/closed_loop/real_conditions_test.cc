// Real flight conditions in scenario files (rotors:, wind:, seed): parsing, and what the
// closed loop of closed_loop/closed_loop.cc does with them, checked against independent facts
// (exact mixer inversion, the drag law, static equilibrium of the payload in a steady wind).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/time_series_math.h"
#include "closed_loop/closed_loop.h"
#include "closed_loop/scenario_runner.h"
#include "config/config_error.h"
#include "config/scenario.h"
#include "slung_source_paths.h"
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
  // The same flight with the freeze switched off, for comparison.
  Scenario unfrozen = s;
  unfrozen.rotors.freeze_estimator_when_saturated = false;
  const FlightResult u = RunScenario(unfrozen);
  const Eigen::VectorXd m_hat = r.log.Column("m_hat");
  const Eigen::VectorXd m_hat_unfrozen = u.log.Column("m_hat");
  // Without the freeze the estimate winds up while the climb is thrust-limited (the vertical
  // error grows, and m̂ integrates k_m u_z as if the payload were heavier); with it, m̂
  // approaches the true mass from below.
  const double m_p = s.vehicle.payload_mass;
  EXPECT_GT(m_hat_unfrozen.maxCoeff(), 1.2 * m_p);
  EXPECT_LE(m_hat.maxCoeff(), 1.01 * m_p);
  // It still converges to the true mass once the rotors have margin again.
  EXPECT_NEAR(m_hat[r.log.size() - 1], m_p, 0.01 * m_p);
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

TEST(RealConditionsTest, NoiselessSampledControlApproachesContinuousControl) {
  // With no noise, sampling at h and holding the controls is a perturbation of order h of
  // the continuous loop: halving h roughly halves the deviation of the flight (first order).
  const FlightResult continuous = RunScenario(Parse(kShortFlight));
  auto deviation = [&](double h) {
    const FlightResult r = RunScenario(Parse(
        std::string(kShortFlight) + "measurement: {sample_period: " + std::to_string(h) + "}\n"));
    double worst = 0.0;
    for (const char* channel : {"x", "y", "z"}) {
      worst = std::max(
          worst, (r.log.Column(channel) - continuous.log.Column(channel)).cwiseAbs().maxCoeff());
    }
    return worst;
  };
  const double coarse = deviation(0.004);
  const double fine = deviation(0.002);
  EXPECT_GT(coarse, 1e-5);  // sampling does change the flight
  EXPECT_LT(coarse, 0.05);
  EXPECT_NEAR(coarse / fine, 2.0, 0.5);
}

TEST(RealConditionsTest, NoisySensorsExampleFliesWithTheFilterTrackingTheSwing) {
  const Scenario s =
      LoadScenario(std::string(SLUNG_SOURCE_DIR) + "/examples/scenarios/noisy-sensors.yaml");
  ASSERT_TRUE(s.measurement.enabled);
  ASSERT_TRUE(s.measurement.swing_kalman_filter);
  const FlightResult r = RunScenario(s);
  // The filter's swing (what the controller sees) against the truth, after the start-up
  // transient: the angle error is below the raw measurement noise (it filters), and the rate,
  // which is not measured at all, is far better than differencing the noisy angles, whose
  // error has std σ√2/h.
  double angle_error = 0.0, rate_error = 0.0;
  int n = 0;
  for (int k = 0; k < r.log.size(); ++k) {
    if (r.log.time(k) < 1.0) continue;
    const double ea = r.log.value(k, r.log.ColumnIndex("alpha_seen")) -
                      r.log.value(k, r.log.ColumnIndex("alpha"));
    const double er = r.log.value(k, r.log.ColumnIndex("alpha_dot_seen")) -
                      r.log.value(k, r.log.ColumnIndex("alpha_dot"));
    angle_error += ea * ea;
    rate_error += er * er;
    ++n;
  }
  angle_error = std::sqrt(angle_error / n);
  rate_error = std::sqrt(rate_error / n);
  const double sigma = s.measurement.sensor.swing_angle_std;
  EXPECT_LT(angle_error, sigma);
  EXPECT_LT(rate_error, 0.05 * std::sqrt(2.0) * sigma / s.measurement.sensor.sample_period);
  // And the task is still done: at the set point at the end, with the mass estimated.
  const int last = r.log.size() - 1;
  const Eigen::Vector3d e(r.log.value(last, r.log.ColumnIndex("x")) - 1.0,
                          r.log.value(last, r.log.ColumnIndex("y")) - 1.0,
                          r.log.value(last, r.log.ColumnIndex("z")) - 1.0);
  EXPECT_LT(e.norm(), 0.05);
  EXPECT_NEAR(r.log.value(last, r.log.ColumnIndex("m_hat")), 1.0, 0.05);
}

TEST(RealConditionsTest, MeasurementKeysAreChecked) {
  EXPECT_THAT([] { Parse("measurement: {swing_estimator: {type: kalman}}\n"); },
              ThrowsMessage<ConfigError>(HasSubstr("key 'measurement.noise.swing'")));
  EXPECT_THAT(
      [] {
        Parse(
            "measurement: {noise: {swing: 0.01, swing_rate: 0.1}, "
            "swing_estimator: {type: kalman}}\n");
      },
      ThrowsMessage<ConfigError>(HasSubstr("key 'measurement.noise.swing_rate'")));
  EXPECT_THAT([] { Parse("measurement: {sample_period: 0.5}\n"); },
              ThrowsMessage<ConfigError>(HasSubstr("key 'measurement.sample_period'")));
  const Scenario s =
      Parse("measurement: {noise: {swing: 0.01}, swing_estimator: {type: kalman}}\n");
  nlohmann::json yaml_friendly = ScenarioToJson(s);
  yaml_friendly["controller"].erase("gain_schedule_description");
  EXPECT_EQ(ScenarioToJson(ParseScenario(yaml_friendly.dump(), "resolved.json")),
            ScenarioToJson(s));
}

}  // namespace
}  // namespace slung
