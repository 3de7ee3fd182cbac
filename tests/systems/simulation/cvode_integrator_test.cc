#include "systems/simulation/cvode_integrator.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "systems/framework/diagram_builder.h"
#include "systems/primitives/gain.h"
#include "systems/simulation/simulator.h"
#include "tests/common/test_systems.h"

namespace slung {
namespace {

// The oscillator as a 3-block diagram: two integrators and a gain (ẍ = -ω² x).
std::unique_ptr<Diagram> HarmonicOscillator(double omega, double x0, double v0) {
  DiagramBuilder builder;
  auto* velocity = builder.AddSystem<test::IntegratorBlock>(1, v0, "velocity");
  auto* position = builder.AddSystem<test::IntegratorBlock>(1, x0, "position");
  auto* spring = builder.AddSystem<Gain>(-omega * omega, 1, "spring");
  builder.Connect(velocity->get_output_port(), position->get_input_port());
  builder.Connect(position->get_output_port(), spring->get_input_port());
  builder.Connect(spring->get_output_port(), velocity->get_input_port());
  builder.ExportOutput(position->get_output_port(), "x");
  return builder.Build("oscillator");
}

class CvodeMethodTest : public ::testing::TestWithParam<SimulatorConfig::Integrator> {};

TEST_P(CvodeMethodTest, HarmonicOscillatorMatchesAnalyticSolution) {
  const double omega = 2.0, x0 = 0.7, v0 = -0.3;
  auto diagram = HarmonicOscillator(omega, x0, v0);
  SimulatorConfig config;
  config.integrator = GetParam();
  // BDF (orders <= 5) needs a tighter setting than Adams (<= 12) for the same accuracy.
  config.relative_tolerance = GetParam() == SimulatorConfig::Integrator::kCvodeBdf ? 1e-11 : 1e-10;
  config.absolute_tolerance = 1e-12;
  Simulator sim(*diagram, nullptr, config);
  double worst = 0.0;
  for (double t = 0.5; t <= 10.0 + 1e-12; t += 0.5) {
    sim.AdvanceTo(t);
    const double x = diagram->get_output_port(0).Eval(sim.get_context())[0];
    const double exact = x0 * std::cos(omega * t) + v0 / omega * std::sin(omega * t);
    const double amplitude = std::hypot(x0, v0 / omega);
    worst = std::max(worst, std::abs(x - exact) / amplitude);
  }
  EXPECT_LT(worst, 1e-8);
  EXPECT_GT(sim.statistics().steps, 0);
  EXPECT_GE(sim.statistics().rhs_evaluations, sim.statistics().steps);
}

TEST_P(CvodeMethodTest, DampedSpringMassMatchesAnalyticSolution) {
  const double m = 1.5, c = 0.4, k = 6.0, x0 = 1.0, v0 = 0.5;
  DiagramBuilder builder;
  auto* mass = builder.AddSystem<test::SpringMass>(m, 0.0, 0.0, x0, v0);
  Eigen::MatrixXd gains(1, 2);
  gains << -k, -c;  // spring and damper as a feedback gain
  auto* force = builder.AddSystem<Gain>(gains, "spring_damper");
  builder.Connect(mass->get_output_port(), force->get_input_port());
  builder.Connect(force->get_output_port(), mass->get_input_port());
  auto diagram = builder.Build();
  SimulatorConfig config;
  config.integrator = GetParam();
  config.relative_tolerance = GetParam() == SimulatorConfig::Integrator::kCvodeBdf ? 1e-11 : 1e-10;
  config.absolute_tolerance = 1e-12;
  Simulator sim(*diagram, nullptr, config);
  for (double t = 1.0; t <= 8.0; t += 1.0) {
    sim.AdvanceTo(t);
    const double x = sim.get_context().get_continuous_state()[0];
    const double exact = test::DampedOscillatorPosition(m, c, k, x0, v0, t);
    EXPECT_NEAR(x, exact, 1e-8 * std::max(1e-3, std::abs(exact))) << "t = " << t;
  }
}

INSTANTIATE_TEST_SUITE_P(AdamsAndBdf, CvodeMethodTest,
                         ::testing::Values(SimulatorConfig::Integrator::kCvodeAdams,
                                           SimulatorConfig::Integrator::kCvodeBdf));

// ẋ = x²: blows up at t = 1/x0.
class BlowUp final : public LeafSystem {
 public:
  BlowUp() : LeafSystem("blow_up") { DeclareContinuousState(Eigen::VectorXd::Constant(1, 1.0)); }

 private:
  void DoCalcTimeDerivatives(const Context& c, Eigen::Ref<Eigen::VectorXd> d) const override {
    d[0] = c.get_continuous_state()[0] * c.get_continuous_state()[0];
  }
};

TEST(CvodeIntegratorTest, FiniteTimeBlowUpThrowsWithTheTime) {
  BlowUp system;
  Simulator sim(system);
  try {
    sim.AdvanceTo(2.0);
    FAIL() << "expected a SimulationError";
  } catch (const SimulationError& e) {
    EXPECT_GT(e.time(), 0.9);
    EXPECT_LT(e.time(), 1.0 + 1e-6);
    EXPECT_THAT(e.what(), ::testing::HasSubstr("simulation failed at t = "));
  }
}

// A right-hand side that throws: the exception comes back as a SimulationError with the time.
class ThrowsLate final : public LeafSystem {
 public:
  ThrowsLate() : LeafSystem("throws") { DeclareContinuousState(Eigen::VectorXd::Zero(1)); }

 private:
  void DoCalcTimeDerivatives(const Context& c, Eigen::Ref<Eigen::VectorXd> d) const override {
    if (c.get_time() > 0.25) throw std::runtime_error("cable went singular");
    d[0] = 1.0;
  }
};

TEST(CvodeIntegratorTest, ExceptionInRightHandSideCarriesTimeAndCause) {
  ThrowsLate system;
  Simulator sim(system);
  try {
    sim.AdvanceTo(1.0);
    FAIL() << "expected a SimulationError";
  } catch (const SimulationError& e) {
    EXPECT_GT(e.time(), 0.0);
    EXPECT_LE(e.time(), 1.0);
    EXPECT_THAT(e.what(), ::testing::HasSubstr("cable went singular"));
  }
}

TEST(CvodeIntegratorTest, TooMuchWorkIsReported) {
  auto diagram = HarmonicOscillator(200.0, 1.0, 0.0);
  SimulatorConfig config;
  config.max_steps = 50;
  config.relative_tolerance = 1e-12;
  config.absolute_tolerance = 1e-14;
  Simulator sim(*diagram, nullptr, config);
  try {
    sim.AdvanceTo(10.0);
    FAIL() << "expected a SimulationError";
  } catch (const SimulationError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("CV_TOO_MUCH_WORK"));
    EXPECT_GT(e.time(), 0.0);
  }
}

}  // namespace
}  // namespace slung
