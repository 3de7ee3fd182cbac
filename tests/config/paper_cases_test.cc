// The paper's four cases: their definitions (config/paper_cases.h) against the shipped example
// files, and the cases flown from examples/scenarios/, checked against what the paper claims
// for its controller where a faithful implementation supports the claim, and against an
// independent prediction where it does not (docs/results.md reports the measured figures).
#include "config/paper_cases.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "analysis/metrics.h"
#include "closed_loop/scenario_runner.h"
#include "config/scenario.h"
#include "slung_source_paths.h"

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

TEST(PaperCasesTest, FourCasesInTableOrder) {
  const auto& cases = PaperCases();
  ASSERT_EQ(cases.size(), 4u);
  EXPECT_EQ(cases[0].name, "p2p-0.5");
  EXPECT_EQ(cases[3].name, "helix-1");
  EXPECT_FALSE(cases[1].helix);
  EXPECT_TRUE(cases[2].helix);
  EXPECT_DOUBLE_EQ(cases[1].payload_mass, 1.0);
  EXPECT_DOUBLE_EQ(cases[0].paper_eta[3], 2.30);  // η_α, p̈_d = 0, 0.5 kg
  EXPECT_DOUBLE_EQ(cases[2].paper_eta[1], 0.03);  // η_y, p̈_d ≠ 0, 0.5 kg
}

// The built-in scenarios are exactly the shipped example files (every resolved parameter), so
// `slung reproduce` and `slung simulate examples/scenarios/paper-*.yaml` fly the same cases.
TEST(PaperCasesTest, ScenariosMatchTheExampleFiles) {
  const std::map<std::string, std::string> files = {{"p2p-0.5", "paper-p2p-0.5kg.yaml"},
                                                    {"p2p-1", "paper-p2p-1kg.yaml"},
                                                    {"helix-0.5", "paper-helix-0.5kg.yaml"},
                                                    {"helix-1", "paper-helix-1kg.yaml"}};
  for (const PaperCase& c : PaperCases()) {
    const std::string path =
        std::string(SLUNG_SOURCE_DIR) + "/examples/scenarios/" + files.at(c.name);
    const Scenario loaded = LoadScenario(path);
    EXPECT_EQ(ScenarioToJson(MakePaperScenario(c, ControllerType::kVarParam)).dump(),
              ScenarioToJson(loaded).dump())
        << c.name;
    // The SMC flight differs in the controller only.
    nlohmann::json smc = ScenarioToJson(MakePaperScenario(c, ControllerType::kSmc));
    nlohmann::json var = ScenarioToJson(loaded);
    EXPECT_EQ(smc["controller"]["type"], "smc");
    EXPECT_TRUE(smc["controller"].contains("smc"));
    smc.erase("controller");
    var.erase("controller");
    EXPECT_EQ(smc.dump(), var.dump()) << c.name;
  }
  // An unknown controller cannot be asked for: the type is an enum, read from its name table.
  static_assert(!std::is_invocable_v<decltype(MakePaperScenario), PaperCase, std::string>);
  EXPECT_FALSE(ParseControllerType("pid").has_value());
}

TEST(PaperCasesTest, FindPaperCaseByName) {
  ASSERT_NE(FindPaperCase("helix-0.5"), nullptr);
  EXPECT_EQ(FindPaperCase("helix-0.5"), &PaperCases()[2]);
  EXPECT_EQ(FindPaperCase("p2p-2"), nullptr);
  EXPECT_EQ(FindPaperCase(""), nullptr);
  EXPECT_EQ(PaperCaseNames(), "p2p-0.5, p2p-1, helix-0.5, helix-1");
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

INSTANTIATE_TEST_SUITE_P(Paper, HelixTest,
                         ::testing::Values("paper-helix-0.5kg", "paper-helix-1kg"));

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
