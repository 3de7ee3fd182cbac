#include "systems/simulation/simulator.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "systems/framework/diagram_builder.h"
#include "systems/primitives/gain.h"
#include "systems/primitives/vector_log_sink.h"
#include "systems/primitives/zero_order_hold.h"
#include "tests/common/allocation_counter.h"
#include "tests/common/test_systems.h"

namespace slung {
namespace {

// Records the times and discrete-state values at which its update fires.
class Sampler final : public LeafSystem {
 public:
  explicit Sampler(double period, double offset = 0.0) : LeafSystem("sampler") {
    DeclareDiscreteState(Eigen::VectorXd::Zero(1));
    DeclareRecording(1);
    DeclarePeriodicDiscreteUpdateEvent(period, offset, &Sampler::Update);
  }

 private:
  void Update(const Context& c, Eigen::VectorXd* next) const {
    c.get_mutable_recording(0).Append(c.get_time(), Eigen::VectorXd::Constant(1, c.get_time()));
    (*next)[0] += 1.0;
  }
};

TEST(SimulatorTest, PeriodicUpdatesFireAtExactMultiplesOfThePeriod) {
  const double period = 0.1;
  Sampler sampler(period);
  Simulator sim(sampler);
  sim.AdvanceTo(1.0);
  const TimeSeries& fired = sim.get_context().get_recording(0);
  ASSERT_EQ(fired.size(), 11);  // t = 0, 0.1, ..., 1.0
  for (int k = 0; k < fired.size(); ++k) EXPECT_EQ(fired.time(k), k * period) << k;
  EXPECT_EQ(sim.get_context().get_discrete_state()[0], 11.0);
}

TEST(SimulatorTest, PeriodicUpdatesWithOffsetAndContinuousState) {
  // A discrete sampler beside a continuous oscillator: CVODE must stop at each update.
  DiagramBuilder builder;
  builder.AddSystem<test::ClosedLoopSpringMass>(1.0, 0.1, 4.0, 0.0, 0.0, 1.0, 0.0);
  auto* sampler = builder.AddSystem<Sampler>(0.25, 0.05);
  auto diagram = builder.Build();
  Simulator sim(*diagram);
  sim.AdvanceTo(2.0);
  const TimeSeries& fired =
      diagram->GetSubsystemContext(*sampler, sim.get_context()).get_recording(0);
  ASSERT_EQ(fired.size(), 8);
  for (int k = 0; k < fired.size(); ++k) EXPECT_EQ(fired.time(k), 0.05 + k * 0.25);
}

TEST(SimulatorTest, ZeroOrderHoldSamplesAndHolds) {
  // ZOH of the oscillator position: the held value equals x at the last sample time.
  DiagramBuilder builder;
  auto* mass = builder.AddSystem<test::SpringMass>(1.0, 0.0, 1.0, 1.0, 0.0);
  Eigen::MatrixXd k(1, 2);
  k << -0.0, 0.0;
  auto* zero = builder.AddSystem<Gain>(k, "zero");
  Eigen::MatrixXd pick(1, 2);
  pick << 1.0, 0.0;
  auto* position = builder.AddSystem<Gain>(pick, "position");
  auto* zoh = builder.AddSystem<ZeroOrderHold>(0.5, 1);
  builder.Connect(mass->get_output_port(), zero->get_input_port());
  builder.Connect(zero->get_output_port(), mass->get_input_port());
  builder.Connect(mass->get_output_port(), position->get_input_port());
  builder.Connect(position->get_output_port(), zoh->get_input_port());
  auto diagram = builder.Build();
  SimulatorConfig config;
  config.relative_tolerance = 1e-10;
  config.absolute_tolerance = 1e-12;
  Simulator sim(*diagram, nullptr, config);
  sim.AdvanceTo(1.2);
  const double held =
      zoh->get_output_port().Eval(diagram->GetSubsystemContext(*zoh, sim.get_context()))[0];
  EXPECT_NEAR(held, std::cos(1.0), 1e-8);
}

TEST(SimulatorTest, LogSinkRecordsAtItsPeriodIncludingTheStart) {
  DiagramBuilder builder;
  auto* mass = builder.AddSystem<test::SpringMass>(1.0, 0.0, 1.0, 1.0, 0.0);
  Eigen::MatrixXd k(1, 2);
  k << 0.0, 0.0;
  auto* zero = builder.AddSystem<Gain>(k, "zero");
  auto* log = builder.AddSystem<VectorLogSink>(2, 0.01, std::vector<std::string>{"x", "v"});
  builder.Connect(mass->get_output_port(), zero->get_input_port());
  builder.Connect(zero->get_output_port(), mass->get_input_port());
  builder.Connect(mass->get_output_port(), log->get_input_port());
  auto diagram = builder.Build();
  SimulatorConfig config;
  config.relative_tolerance = 1e-10;
  config.absolute_tolerance = 1e-12;
  Simulator sim(*diagram, nullptr, config);
  sim.AdvanceTo(3.0);
  const TimeSeries& series = log->FindLog(sim.get_context());
  ASSERT_EQ(series.size(), 301);
  for (int i = 0; i < series.size(); i += 37) {
    EXPECT_NEAR(series.value(i, 0), std::cos(series.time(i)), 1e-8);
    EXPECT_NEAR(series.value(i, series.ColumnIndex("v")), -std::sin(series.time(i)), 1e-8);
  }
}

TEST(SimulatorTest, MonitorSeesEveryStepAndInvariantViolationStops) {
  class Bounded final : public LeafSystem {
   public:
    Bounded() : LeafSystem("bounded") { DeclareContinuousState(Eigen::VectorXd::Zero(1)); }

   private:
    void DoCalcTimeDerivatives(const Context&, Eigen::Ref<Eigen::VectorXd> d) const override {
      d[0] = 1.0;
    }
    std::string DoCheckInvariants(const Context& c) const override {
      return c.get_continuous_state()[0] > 0.505 ? "x exceeded 0.505" : "";
    }
  };
  Bounded system;
  SimulatorConfig config;
  config.integrator = SimulatorConfig::Integrator::kRungeKutta4;
  config.rk4_step_size = 0.01;
  Simulator sim(system, nullptr, config);
  int calls = 0;
  sim.set_monitor([&](const Context&) { ++calls; });
  try {
    sim.AdvanceTo(1.0);
    FAIL();
  } catch (const SimulationError& e) {
    EXPECT_NEAR(e.time(), 0.51, 1e-9);
    EXPECT_THAT(e.what(), ::testing::HasSubstr("x exceeded 0.505"));
  }
  EXPECT_EQ(calls, 51);  // t = 0 and the 50 steps up to 0.50; the 51st step fails
}

// dx/dt = a + b cos(2 pi t / h): over each step of length h it truly moves by a h, but with
// b = 3a the RK4 stages (a+b, a-b, a-b, a+b) weigh to exactly 0, so RK4 leaves x unchanged:
// a silent wrong result the simulator must refuse.
class AliasedRate final : public LeafSystem {
 public:
  AliasedRate(double x0, double a, double b, double period)
      : LeafSystem("aliased"), a_(a), b_(b), period_(period) {
    DeclareContinuousState(Eigen::VectorXd::Constant(1, x0));
  }

 private:
  void DoCalcTimeDerivatives(const Context& c, Eigen::Ref<Eigen::VectorXd> xdot) const override {
    xdot[0] = a_ + b_ * std::cos(2.0 * M_PI * c.get_time() / period_);
  }
  double a_, b_, period_;
};

TEST(SimulatorTest, StateThatStopsChangingIsANumericalFailure) {
  SimulatorConfig config;
  config.integrator = SimulatorConfig::Integrator::kRungeKutta4;
  config.rk4_step_size = 1.0 / 64;  // t = k h exactly: the cosines are exactly 1 and -1
  {
    AliasedRate frozen(1.0, 1.0, 3.0, config.rk4_step_size);
    Simulator sim(frozen, nullptr, config);
    try {
      sim.AdvanceTo(1.0);
      FAIL() << "x stayed at " << sim.get_context().get_continuous_state()[0];
    } catch (const SimulationError& e) {
      EXPECT_EQ(e.time(), config.rk4_step_size);  // the first step
      EXPECT_THAT(e.what(), ::testing::HasSubstr("the state stopped changing"));
      EXPECT_THAT(e.what(), ::testing::HasSubstr("component 0"));
    }
  }
  {  // Detuned (b = 2a) the same system moves and is accepted.
    AliasedRate moving(1.0, 1.0, 2.0, config.rk4_step_size);
    Simulator sim(moving, nullptr, config);
    sim.AdvanceTo(1.0);
    EXPECT_GT(sim.get_context().get_continuous_state()[0], 1.0);
  }
  {  // A rate too small to show in x (1e-3 per step on 1e20) is rounding, not a failure.
    AliasedRate rounding(1e20, 0.064, 0.0, config.rk4_step_size);
    Simulator sim(rounding, nullptr, config);
    sim.AdvanceTo(1.0);
    EXPECT_EQ(sim.get_context().get_continuous_state()[0], 1e20);
  }
  {  // At rest nothing moves and nothing should.
    AliasedRate rest(2.0, 0.0, 0.0, config.rk4_step_size);
    Simulator sim(rest, nullptr, config);
    sim.AdvanceTo(1.0);
    EXPECT_EQ(sim.get_context().get_continuous_state()[0], 2.0);
  }
}

TEST(SimulatorTest, RightHandSidePathMakesNoHeapAllocation) {
  if (!test::kAllocationCounting) GTEST_SKIP() << "allocation counting is off under sanitizers";
  {  // The counter sees Eigen's allocations (malloc), not only operator new.
    const long before = test::AllocationCount();
    Eigen::VectorXd v(51);
    v.setZero();
    EXPECT_GT(test::AllocationCount(), before);
  }
  DiagramBuilder builder;
  auto* velocity = builder.AddSystem<test::IntegratorBlock>(1, 0.0, "velocity");
  auto* position = builder.AddSystem<test::IntegratorBlock>(1, 1.0, "position");
  auto* spring = builder.AddSystem<Gain>(-4.0, 1, "spring");
  builder.Connect(velocity->get_output_port(), position->get_input_port());
  builder.Connect(position->get_output_port(), spring->get_input_port());
  builder.Connect(spring->get_output_port(), velocity->get_input_port());
  auto diagram = builder.Build();
  auto context = diagram->CreateDefaultContext();
  Eigen::VectorXd xdot(2);
  diagram->CalcTimeDerivatives(*context, xdot);  // warm-up
  const long before = test::AllocationCount();
  for (int i = 0; i < 1000; ++i) {
    context->SetTimeAndContinuousState(i * 1e-3, Eigen::Vector2d(i, -i).data());
    diagram->CalcTimeDerivatives(*context, xdot);
  }
  EXPECT_EQ(test::AllocationCount() - before, 0);

  // The whole integration loop, after initialisation, allocates nothing either.
  Simulator sim(*diagram);
  sim.AdvanceTo(0.1);
  const long before_run = test::AllocationCount();
  sim.AdvanceTo(10.0);
  EXPECT_EQ(test::AllocationCount() - before_run, 0);
}

TEST(SimulatorTest, LoggingDoesNotPerturbTheSolution) {
  // Outputs between steps are interpolated, so the steps CVODE takes, and the final state,
  // must not depend on how often a sink records.
  auto final_state = [](double log_period, int64_t* steps) {
    DiagramBuilder builder;
    auto* mass = builder.AddSystem<test::SpringMass>(1.0, 0.05, 3.0, 1.0, 0.0);
    Eigen::MatrixXd k(1, 2);
    k << -1.0, -0.2;
    auto* gain = builder.AddSystem<Gain>(k, "feedback");
    builder.Connect(mass->get_output_port(), gain->get_input_port());
    builder.Connect(gain->get_output_port(), mass->get_input_port());
    if (log_period > 0) {
      auto* log = builder.AddSystem<VectorLogSink>(2, log_period);
      builder.Connect(mass->get_output_port(), log->get_input_port());
    }
    auto diagram = builder.Build();
    Simulator sim(*diagram);
    sim.AdvanceTo(10.0);
    *steps = sim.statistics().steps;
    return Eigen::VectorXd(sim.get_context().get_continuous_state());
  };
  int64_t s0 = 0, s1 = 0, s2 = 0;
  const Eigen::VectorXd none = final_state(0.0, &s0);
  EXPECT_EQ(final_state(0.01, &s1), none);
  EXPECT_EQ(final_state(0.7, &s2), none);
  EXPECT_EQ(s1, s0);
  EXPECT_EQ(s2, s0);
}

TEST(SimulatorTest, ChangesToTheContextBetweenAdvancesAreHonoured) {
  // ẋ = u with a fixed input: changing the input and the state between AdvanceTo calls must
  // restart CVODE from the new values, not continue from its own copy.
  test::IntegratorBlock block(1, 0.0, "x");
  Simulator sim(block);
  block.get_input_port().FixValue(&sim.get_mutable_context(), 1.0);
  sim.AdvanceTo(1.0);
  EXPECT_NEAR(sim.get_context().get_continuous_state()[0], 1.0, 1e-9);
  sim.get_mutable_context().get_mutable_continuous_state()[0] = 10.0;
  block.get_input_port().FixValue(&sim.get_mutable_context(), -2.0);
  sim.AdvanceTo(2.0);
  EXPECT_NEAR(sim.get_context().get_continuous_state()[0], 8.0, 1e-9);
  EXPECT_EQ(sim.statistics().reinitializations, 2);
  sim.AdvanceTo(3.0);  // no change: no restart
  EXPECT_EQ(sim.statistics().reinitializations, 2);
}

// ẋ = w(t): a 1-cosine bump (A/2)(1 − cos(2π(t − t0)/d)) on [t0, t0 + d], zero elsewhere,
// with or without breakpoints at its ends. Its integral is A d / 2.
class Bump final : public LeafSystem {
 public:
  Bump(double t0, double d, double amplitude, bool breakpoints)
      : LeafSystem("bump"), t0_(t0), d_(d), amplitude_(amplitude) {
    DeclareContinuousState(Eigen::VectorXd::Zero(1));
    if (breakpoints) {
      DeclareBreakpoint(t0);
      DeclareBreakpoint(t0 + d);
    }
  }

 private:
  void DoCalcTimeDerivatives(const Context& c, Eigen::Ref<Eigen::VectorXd> dx) const override {
    const double tau = (c.get_time() - t0_) / d_;
    dx[0] = (tau > 0.0 && tau < 1.0) ? 0.5 * amplitude_ * (1.0 - std::cos(2.0 * M_PI * tau)) : 0.0;
  }
  double t0_, d_, amplitude_;
};

TEST(SimulatorTest, BreakpointsKeepAStepFromPassingOverAnInputUnseen) {
  // At rest before the bump, CVODE's error estimate is zero and its steps grow until one
  // passes over the whole bump (every point it samples has ẋ = 0): x stays 0. With the bump's
  // ends declared as breakpoints the integrator restarts at t0 and integrates it.
  const double t0 = 3.0, d = 2.0, amplitude = 8.0;
  for (bool breakpoints : {false, true}) {
    Bump bump(t0, d, amplitude, breakpoints);
    SimulatorConfig config;
    config.relative_tolerance = config.absolute_tolerance = 1e-10;
    Simulator sim(bump, nullptr, config);
    sim.AdvanceTo(12.0);
    const double x = sim.get_context().get_continuous_state()[0];
    if (breakpoints) {
      EXPECT_NEAR(x, 0.5 * amplitude * d, 1e-7);
    } else {
      // The control: without them the bump is (at least half) missed.
      EXPECT_LT(std::abs(x), 0.25 * amplitude * d);
    }
  }
  Bump bump(t0, d, amplitude, true);
  std::vector<double> times;
  bump.CollectBreakpoints(&times);
  EXPECT_EQ(times, (std::vector<double>{t0, t0 + d}));
  EXPECT_THROW(Bump(NAN, d, amplitude, true), std::invalid_argument);
}

TEST(SimulatorTest, AdvanceBackwardsIsRejected) {
  test::ClosedLoopSpringMass system(1.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0);
  Simulator sim(system);
  sim.AdvanceTo(1.0);
  EXPECT_THROW(sim.AdvanceTo(0.5), std::invalid_argument);
}

}  // namespace
}  // namespace slung
