#include "systems/simulation/runge_kutta4_integrator.h"

#include <gtest/gtest.h>

#include <cmath>

#include "systems/simulation/simulator.h"
#include "tests/common/test_systems.h"

namespace slung {
namespace {

double FinalError(double h) {
  const double m = 1.0, c = 0.2, k = 4.0, x0 = 1.0, v0 = 0.0;
  test::ClosedLoopSpringMass system(m, c, k, 0.0, 0.0, x0, v0);
  SimulatorConfig config;
  config.integrator = SimulatorConfig::Integrator::kRungeKutta4;
  config.rk4_step_size = h;
  Simulator sim(system, nullptr, config);
  sim.AdvanceTo(5.0);
  return std::abs(sim.get_context().get_continuous_state()[0] -
                  test::DampedOscillatorPosition(m, c, k, x0, v0, 5.0));
}

TEST(RungeKutta4IntegratorTest, FourthOrderConvergence) {
  const double e1 = FinalError(0.02);
  const double e2 = FinalError(0.01);
  const double e3 = FinalError(0.005);
  // Halving the step cuts the error about 2^4 = 16 times.
  EXPECT_NEAR(e1 / e2, 16.0, 2.0);
  EXPECT_NEAR(e2 / e3, 16.0, 2.0);
  EXPECT_LT(e3, 1e-8);
}

TEST(RungeKutta4IntegratorTest, StepsLandOnTargets) {
  test::ClosedLoopSpringMass system(1.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0);
  SimulatorConfig config;
  config.integrator = SimulatorConfig::Integrator::kRungeKutta4;
  config.rk4_step_size = 0.3;
  Simulator sim(system, nullptr, config);
  sim.AdvanceTo(1.0);
  EXPECT_EQ(sim.get_context().get_time(), 1.0);
  EXPECT_EQ(sim.statistics().steps, 4);  // 0.3, 0.6, 0.9, 1.0
  EXPECT_EQ(sim.statistics().rhs_evaluations, 16);
}

TEST(RungeKutta4IntegratorTest, RejectsNonPositiveStep) {
  test::ClosedLoopSpringMass system(1.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0);
  auto context = system.CreateDefaultContext();
  EXPECT_THROW(RungeKutta4Integrator(system, context.get(), 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace slung
