// Payload pick-up and release in flight: the true mass steps, the estimator follows.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/time_series_math.h"
#include "closed_loop/scenario_runner.h"
#include "config/config_error.h"
#include "config/scenario.h"
#include "slung_source_paths.h"
#include "systems/simulation/simulation_error.h"

namespace slung {
namespace {

TEST(PayloadChangeTest, EstimatorConvergesToEachNewMass) {
  const Scenario s = LoadScenario(std::string(SLUNG_SOURCE_DIR) +
                                  "/examples/scenarios/payload-pickup-release.yaml");
  ASSERT_EQ(s.payload_changes.size(), 2u);
  const FlightResult r = RunScenario(s);
  const int m_hat = r.log.ColumnIndex("m_hat");
  const int tension = r.log.ColumnIndex("tension");
  const double g = s.vehicle.gravity;
  // Just before each change the estimate has converged to the mass then carried; at rest the
  // cable carries exactly m_p g.
  EXPECT_NEAR(Interpolate(r.log, m_hat, 9.99), 0.2, 2e-3);
  EXPECT_NEAR(Interpolate(r.log, tension, 9.99), 0.2 * g, 1e-3);
  EXPECT_NEAR(Interpolate(r.log, m_hat, 24.99), 1.0, 1e-2);
  EXPECT_NEAR(Interpolate(r.log, tension, 24.99), 1.0 * g, 1e-2);
  EXPECT_NEAR(Interpolate(r.log, m_hat, 40.0), 0.2, 2e-3);
  // Right after the pick-up the estimate still lags the truth.
  EXPECT_LT(Interpolate(r.log, m_hat, 10.2), 0.9);
}

TEST(PayloadChangeTest, ChangesAreValidated) {
  EXPECT_THAT(
      [] {
        ParseScenario("payload: {changes: [{time: 5, mass: 1}, {time: 4, mass: 2}]}\n", "c.yaml");
      },
      ::testing::ThrowsMessage<ConfigError>(
          ::testing::HasSubstr("key 'payload.changes[1].time': expected change times")));
  EXPECT_THROW(ParseScenario("payload: {changes: [{time: 30, mass: 1}]}\n", "c.yaml"),
               ConfigError);  // after the 20-s default duration
  EXPECT_THROW(ParseScenario("payload: {changes: [{time: 3, mass: 0}]}\n", "c.yaml"), ConfigError);
}

// A payload 10^40 times the vehicle's, set through the library (a file is refused by the
// plausibility limits): the vehicle's acceleration is lost in rounding (the taut-cable equations
// cancel terms of size m_p g), so the flight would sit frozen with exit 0. It must fail as a
// numerical failure with its time and cause instead, whether the mass is there from the start
// or arrives by a payload change.
TEST(PayloadChangeTest, AbsurdMassThroughTheLibraryIsANumericalFailure) {
  Scenario s =
      LoadScenario(std::string(SLUNG_SOURCE_DIR) + "/examples/scenarios/paper-p2p-0.5kg.yaml");
  s.duration = 2.0;
  Scenario heavy = s;
  heavy.vehicle.payload_mass = 1e40;
  try {
    RunScenario(heavy);
    ADD_FAILURE() << "a 1e40-kg payload flew";
  } catch (const SimulationError& e) {
    EXPECT_EQ(e.time(), 0.0);
    EXPECT_THAT(e.cause(), ::testing::HasSubstr("lose all precision"));
    EXPECT_THAT(e.cause(), ::testing::HasSubstr("1e+40 kg"));
    // The diagram names the system once; the plant's own text does not repeat it.
    EXPECT_THAT(e.cause(), ::testing::StartsWith("'plant': the payload mass 1e+40 kg"));
  }
  Scenario pickup = s;
  pickup.payload_changes.push_back({0.5, 1e40, false});
  try {
    RunScenario(pickup);
    ADD_FAILURE() << "a 1e40-kg pick-up flew";
  } catch (const SimulationError& e) {
    EXPECT_GE(e.time(), 0.5);
    EXPECT_LT(e.time(), 0.6);
    EXPECT_THAT(e.cause(), ::testing::HasSubstr("lose all precision"));
  }
  s.vehicle.payload_mass = 1e6;  // absurd but below the limit: it falls, and flies to its end
  EXPECT_NO_THROW(RunScenario(s));
}

}  // namespace
}  // namespace slung
