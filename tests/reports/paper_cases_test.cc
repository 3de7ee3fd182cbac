// The paper's four cases, flown from examples/scenarios/, checked against what the paper claims
// for its controller where a faithful implementation supports the claim, and against an
// independent prediction where it does not (docs/results.md reports the measured figures).
#include <cmath>

#include <gtest/gtest.h>

#include "analysis/metrics.h"
#include "config/scenario.h"
#include "closed_loop/scenario_runner.h"

namespace slung {
namespace {

Scenario Load(const std::string& name) {
  return LoadScenario(std::string(SLUNG_SOURCE_DIR) + "/examples/scenarios/" + name + ".yaml");
}

RunMetrics Fly(const Scenario& s, FlightResult* result = nullptr) {
  FlightResult r = RunScenario(s);
  MetricsOptions options;
  options.payload_mass = s.vehicle.payload_mass;
  const RunMetrics m = ComputeRunMetrics(r.log, options);
  if (result != nullptr) *result = std::move(r);
  return m;
}

class PointToPointTest : public ::testing::TestWithParam<const char*> {};

TEST_P(PointToPointTest, ConvergesWithSmallSteadyErrorAndEstimatesTheMass) {
  const Scenario s = Load(GetParam());
  const RunMetrics m = Fly(s);
  // Paper Sec. IV-A: steady-state position error below 0.002 m.
  EXPECT_LT(m.steady_state_position_error, 0.002);
  EXPECT_LT(std::abs(m.x.final_error) + std::abs(m.y.final_error) + std::abs(m.z.final_error),
            0.002);
  // Mass estimate within 1 % of the true payload (drag vanishes at rest, so no bias).
  EXPECT_LT(m.relative_mass_error, 0.01);
  // Swing decays: the residual swing over the last 2 s is far below the peak.
  EXPECT_LT(m.residual_swing, 0.05 * m.peak_swing);
  EXPECT_TRUE(m.settled);
}

INSTANTIATE_TEST_SUITE_P(Paper, PointToPointTest,
                         ::testing::Values("paper-p2p-0.5kg", "paper-p2p-1kg"));

class HelixTest : public ::testing::TestWithParam<const char*> {};

TEST_P(HelixTest, MassEstimateAbsorbsVerticalDragAsPredicted) {
  // On the helix the quadrotor climbs at v_z = 0.3 m/s, so drag pulls down with
  // F_z = μ1 v_z + μ2 |v| v_z (|v| = √(0.3² + 0.3²)). The estimator integrates the z-loop
  // command, which settles where the extra thrust it buys balances that force: the estimate
  // converges to m_p + F_z / g, not to m_p (docs/controllers.md).
  const Scenario s = Load(GetParam());
  const RunMetrics m = Fly(s);
  const double vz = 0.3, speed = std::hypot(0.3, 0.3);
  const double fz = s.drag_mu1 * vz + s.drag_mu2 * speed * vz;
  const double predicted = s.vehicle.payload_mass + fz / s.vehicle.gravity;
  EXPECT_NEAR(m.final_mass_estimate, predicted, 5e-4 * predicted);

  // Without drag the same flight estimates the true mass.
  Scenario no_drag = s;
  no_drag.drag_enabled = false;
  const RunMetrics clean = Fly(no_drag);
  EXPECT_LT(clean.relative_mass_error, 1e-3);
  // Swing stays small and bounded while tracking.
  EXPECT_LT(m.peak_swing, 0.3);
  EXPECT_LT(m.residual_swing, 0.05);
}

INSTANTIATE_TEST_SUITE_P(Paper, HelixTest, ::testing::Values("paper-helix-0.5kg", "paper-helix-1kg"));

TEST(PaperCasesTest, HoverIsAnEquilibriumOfTheClosedLoop) {
  Scenario s = Load("paper-p2p-1kg");
  s.trajectory.set_point = s.initial_position;
  s.initial_mass_estimate = s.vehicle.payload_mass;
  s.duration = 5.0;
  const RunMetrics m = Fly(s);
  EXPECT_LT(m.x.peak + m.y.peak + m.z.peak, 1e-9);
  EXPECT_LT(m.peak_swing, 1e-9);
  EXPECT_NEAR(m.final_mass_estimate, 1.0, 1e-9);
}

}  // namespace
}  // namespace slung
