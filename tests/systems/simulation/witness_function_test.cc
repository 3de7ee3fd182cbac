// Witness functions: localisation (CVODE root finding, RK4 bisection), handlers, simultaneous
// and initial events, logging, and chattering (Zeno) detection, against closed-form balls.

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "systems/framework/diagram_builder.h"
#include "systems/framework/leaf_system.h"
#include "systems/primitives/vector_log_sink.h"
#include "systems/simulation/simulator.h"
#include "tests/common/test_systems.h"

namespace slung {
namespace {

constexpr double kG = 9.81;

/// A ball of unit mass above a floor at z = 0: state [z, v], z̈ = −g. Witness "floor" (z falls
/// through 0) puts the ball on the floor, reverses v with restitution e and records
/// (t, energy after) in recording 0.
class BouncingBall final : public LeafSystem {
 public:
  BouncingBall(double z0, double v0, double restitution, std::string name = "ball")
      : LeafSystem(std::move(name)), e_(restitution) {
    DeclareContinuousState(Eigen::Vector2d(z0, v0));
    DeclareVectorOutputPort("state", 2, &BouncingBall::CalcState, DirectFeedthrough::kNo);
    DeclareRecording(2, {"t", "energy"});
    DeclareWitnessFunction("floor", WitnessDirection::kPositiveThenNonPositive,
                           &BouncingBall::Height, &BouncingBall::Bounce);
  }

 private:
  void DoCalcTimeDerivatives(const Context& c, Eigen::Ref<Eigen::VectorXd> d) const override {
    d[0] = c.get_continuous_state()[1];
    d[1] = -kG;
  }
  void CalcState(const Context& c, Eigen::VectorXd* y) const { *y = c.get_continuous_state(); }
  double Height(const Context& c) const { return c.get_continuous_state()[0]; }
  void Bounce(Context* c) const {
    auto x = c->get_mutable_continuous_state();
    x[0] = 0.0;
    x[1] = -e_ * x[1];
    const double energy = 0.5 * x[1] * x[1] + kG * x[0];
    c->get_mutable_recording(0).Append(c->get_time(), Eigen::Vector2d(c->get_time(), energy));
  }
  double e_;
};

SimulatorConfig Config(SimulatorConfig::Integrator integrator) {
  SimulatorConfig config;
  config.integrator = integrator;
  config.rk4_step_size = 1e-3;
  // The crossing is located to ~1e-13 s on the integrator's solution; the solution's own
  // error is what limits the event time, so CVODE runs with tight tolerances here.
  config.relative_tolerance = 1e-12;
  config.absolute_tolerance = 1e-12;
  return config;
}

class WitnessTest : public ::testing::TestWithParam<SimulatorConfig::Integrator> {};

// First impact of a ball dropped from z0 with upward speed v0: z0 + v0 t − g t²/2 = 0.
double ImpactTime(double z0, double v0) { return (v0 + std::sqrt(v0 * v0 + 2 * kG * z0)) / kG; }

TEST_P(WitnessTest, FallingBallCrossingIsFoundAtTheAnalyticTime) {
  BouncingBall ball(1.3, 0.4, 1.0);
  Simulator sim(ball, nullptr, Config(GetParam()));
  sim.AdvanceTo(0.9);
  ASSERT_EQ(sim.witness_events().size(), 1u);
  const double t_star = ImpactTime(1.3, 0.4);
  EXPECT_NEAR(sim.witness_events()[0].time, t_star, 1e-9);
  EXPECT_EQ(sim.witness_events()[0].description, "ball: floor");
  // After an elastic bounce the ball rises with its impact speed: v(t) = v* − g (t − t*).
  const double v_star = std::sqrt(0.4 * 0.4 + 2 * kG * 1.3);
  EXPECT_NEAR(sim.get_context().get_continuous_state()[1], v_star - kG * (0.9 - t_star), 1e-7);
}

TEST_P(WitnessTest, BouncingBallMatchesTheClosedForm) {
  // Dropped from 1 m with e = 0.8: impact k (k = 0, 1, ...) at t_k = t_0 + Σ_{j<k} 2 eʲ⁺¹ v/g,
  // with energy e^{2(k+1)} v²/2 afterwards (v = √(2 g z0)).
  const double z0 = 1.0, e = 0.8, horizon = 4.0;
  BouncingBall ball(z0, 0.0, e);
  Simulator sim(ball, nullptr, Config(GetParam()));
  sim.AdvanceTo(horizon);
  const double v = std::sqrt(2 * kG * z0);
  std::vector<double> times;
  for (double t = std::sqrt(2 * z0 / kG), speed = v; t < horizon; speed *= e) {
    times.push_back(t);
    t += 2 * e * speed / kG;
  }
  const TimeSeries& record = sim.get_context().get_recording(0);
  ASSERT_EQ(record.size(), static_cast<int>(times.size()));
  ASSERT_EQ(sim.witness_events().size(), times.size());
  for (int k = 0; k < record.size(); ++k) {
    EXPECT_NEAR(record.value(k, 0), times[k], 1e-8) << "impact " << k;
    const double expected = 0.5 * std::pow(e, 2 * (k + 1)) * v * v;
    EXPECT_NEAR(record.value(k, 1), expected, 1e-7 * v * v) << "impact " << k;
  }
}

TEST_P(WitnessTest, ZenoBallStopsWithAChatteringError) {
  // e = 0.5: impacts accumulate at t_∞ = t_0 (1 + 2e/(1 − e)); the run must stop before t_∞,
  // naming the witness, not hang. With a zero minimum interval the time-resolution floor stops
  // RK4 and BDF; CVODE Adams instead misses a root once the hops are ~1e-7 s long and the ball
  // tunnels through the floor, so only the configured interval is checked for it.
  const double t0 = std::sqrt(2.0 / kG), t_inf = t0 * (1 + 2 * 0.5 / 0.5);
  std::vector<double> intervals = {1e-4};
  if (GetParam() != SimulatorConfig::Integrator::kCvodeAdams) intervals.push_back(0.0);
  for (double min_interval : intervals) {
    BouncingBall ball(1.0, 0.0, 0.5);
    SimulatorConfig config = Config(GetParam());
    config.min_event_interval = min_interval;
    Simulator sim(ball, nullptr, config);
    try {
      sim.AdvanceTo(5.0);
      ADD_FAILURE() << "no chattering error with min interval " << min_interval;
    } catch (const SimulationError& error) {
      EXPECT_NE(std::string(error.what()).find("Zeno"), std::string::npos) << error.what();
      EXPECT_NE(std::string(error.what()).find("ball: floor"), std::string::npos);
      EXPECT_LE(error.time(), t_inf + 1e-6);
      EXPECT_GT(error.time(), t0);
    }
  }
}

TEST_P(WitnessTest, EventAtTheInitialTimeFires) {
  // On the floor moving down at t = 0: bounces at once, then lands again at 2 e |v0| / g.
  BouncingBall ball(0.0, -2.0, 0.5);
  Simulator sim(ball, nullptr, Config(GetParam()));
  sim.AdvanceTo(0.3);
  ASSERT_EQ(sim.witness_events().size(), 2u);
  EXPECT_EQ(sim.witness_events()[0].time, 0.0);
  EXPECT_NEAR(sim.witness_events()[1].time, 2 * 0.5 * 2.0 / kG, 1e-9);
}

TEST_P(WitnessTest, SimultaneousEventsInTwoSystemsBothFire) {
  DiagramBuilder builder;
  builder.AddSystem<BouncingBall>(1.0, 0.0, 0.9, "left");
  builder.AddSystem<BouncingBall>(1.0, 0.0, 0.5, "right");
  auto diagram = builder.Build();
  Simulator sim(*diagram, nullptr, Config(GetParam()));
  sim.AdvanceTo(0.5);
  ASSERT_EQ(sim.witness_events().size(), 2u);
  EXPECT_EQ(sim.witness_events()[0].time, sim.witness_events()[1].time);
  EXPECT_EQ(sim.witness_events()[0].description, "left: floor");
  EXPECT_EQ(sim.witness_events()[1].description, "right: floor");
  const auto x = sim.get_context().get_continuous_state();
  const double v = std::sqrt(2 * kG), t = 0.5 - std::sqrt(2 / kG);
  EXPECT_NEAR(x[1], 0.9 * v - kG * t, 1e-7);
  EXPECT_NEAR(x[3], 0.5 * v - kG * t, 1e-7);
}

TEST_P(WitnessTest, EventsBetweenLogSamplesAndLoggingDoesNotMoveThem) {
  // Impact at ≈ 0.4515 s, between samples every 0.1 s. The samples after it follow the
  // post-impact parabola, and the event time is the same with and without the logger.
  auto run = [&](bool log, double* event_time) {
    DiagramBuilder builder;
    auto* ball = builder.AddSystem<BouncingBall>(1.0, 0.0, 0.7);
    if (log) {
      auto* sink = builder.AddSystem<VectorLogSink>(2, 0.1);
      builder.Connect(ball->get_output_port(), sink->get_input_port());
    }
    auto diagram = builder.Build();
    Simulator sim(*diagram, nullptr, Config(GetParam()));
    sim.AdvanceTo(1.0);
    EXPECT_EQ(sim.witness_events().size(), 1u);
    *event_time = sim.witness_events().at(0).time;
    if (!log) return TimeSeries();
    const auto* sink = dynamic_cast<const VectorLogSink*>(&diagram->GetSubsystemByName("logger"));
    return sink->FindLog(sim.get_context());
  };
  double with_log = 0, without_log = 0;
  const TimeSeries samples = run(true, &with_log);
  run(false, &without_log);
  // CVODE interpolates samples, so its steps and roots are bitwise the same; RK4 lands a step
  // on each sample time, which moves its step times by rounding only.
  if (GetParam() == SimulatorConfig::Integrator::kRungeKutta4) {
    EXPECT_NEAR(with_log, without_log, 1e-13);
  } else {
    EXPECT_EQ(with_log, without_log);
  }
  const double t_star = std::sqrt(2 / kG), v_star = 0.7 * std::sqrt(2 * kG);
  ASSERT_EQ(samples.size(), 11);
  for (int k = 0; k < samples.size(); ++k) {
    const double t = samples.time(k);
    const double z = t < t_star ? 1.0 - 0.5 * kG * t * t
                                : v_star * (t - t_star) - 0.5 * kG * (t - t_star) * (t - t_star);
    const double v = t < t_star ? -kG * t : v_star - kG * (t - t_star);
    EXPECT_NEAR(samples.value(k, 0), z, 1e-7) << "t = " << t;
    EXPECT_NEAR(samples.value(k, 1), v, 1e-7) << "t = " << t;
  }
}

/// A point shuttling at unit speed between a floor (x = 0) and a ceiling (x = 1): state [x, v],
/// discrete mode 0 (moving down, "floor" armed) or 1 (moving up, "ceiling" armed). Each guard
/// counts its evaluations in the mode it is disarmed in, where it would still be defined.
class Shuttle final : public LeafSystem {
 public:
  explicit Shuttle(double x0) : LeafSystem("shuttle") {
    DeclareContinuousState(Eigen::Vector2d(x0, -1.0));
    DeclareDiscreteState(Eigen::VectorXd::Zero(1));
    DeclareWitnessFunction("floor", WitnessDirection::kPositiveThenNonPositive, &Shuttle::Floor,
                           &Shuttle::TurnUp, &Shuttle::MovingDown);
    DeclareWitnessFunction("ceiling", WitnessDirection::kPositiveThenNonPositive, &Shuttle::Ceiling,
                           &Shuttle::TurnDown, &Shuttle::MovingUp);
  }
  mutable int disarmed_evaluations = 0;

 private:
  void DoCalcTimeDerivatives(const Context& c, Eigen::Ref<Eigen::VectorXd> d) const override {
    d[0] = c.get_continuous_state()[1];
    d[1] = 0.0;
  }
  bool MovingDown(const Context& c) const { return c.get_discrete_state()[0] == 0.0; }
  bool MovingUp(const Context& c) const { return !MovingDown(c); }
  double Floor(const Context& c) const {
    if (!MovingDown(c)) ++disarmed_evaluations;
    return c.get_continuous_state()[0];
  }
  double Ceiling(const Context& c) const {
    if (!MovingUp(c)) ++disarmed_evaluations;
    return 1.0 - c.get_continuous_state()[0];
  }
  void TurnUp(Context* c) const { Turn(c, 1.0); }
  void TurnDown(Context* c) const { Turn(c, 0.0); }
  void Turn(Context* c, double mode) const {
    c->get_mutable_continuous_state()[1] = mode == 1.0 ? 1.0 : -1.0;
    c->get_mutable_discrete_state()[0] = mode;
  }
};

// Only the witness of the current mode is watched: events alternate at the analytic times
// (x0, x0 + 1, x0 + 2, ...), and neither guard is evaluated in the mode it is disarmed in.
TEST_P(WitnessTest, OnlyArmedWitnessesAreWatched) {
  Shuttle shuttle(0.25);
  Simulator sim(shuttle, nullptr, Config(GetParam()));
  EXPECT_EQ(sim.integrator().num_guards(), 0);
  sim.AdvanceTo(3.5);
  EXPECT_EQ(sim.integrator().num_guards(), 1);
  ASSERT_EQ(sim.witness_events().size(), 4u);
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(sim.witness_events()[k].time, 0.25 + k, 1e-9) << "event " << k;
    EXPECT_EQ(sim.witness_events()[k].description,
              k % 2 == 0 ? "shuttle: floor" : "shuttle: ceiling");
  }
  EXPECT_NEAR(sim.get_context().get_continuous_state()[0], 0.75, 1e-8);  // at 3.5 s
  EXPECT_EQ(shuttle.disarmed_evaluations, 0);
}

// A mode the caller sets between runs arms its witness: turned upwards at 0.5 (x = 0.5), the
// point reaches the ceiling 0.5 s later instead of the floor.
TEST_P(WitnessTest, ACallersChangeOfModeReArmsItsWitness) {
  Shuttle shuttle(1.0);
  Simulator sim(shuttle, nullptr, Config(GetParam()));
  sim.AdvanceTo(0.5);
  Context& c = sim.get_mutable_context();
  c.get_mutable_continuous_state()[1] = 1.0;
  c.get_mutable_discrete_state()[0] = 1.0;
  sim.AdvanceTo(1.2);
  ASSERT_EQ(sim.witness_events().size(), 1u);
  EXPECT_NEAR(sim.witness_events()[0].time, 1.0, 1e-9);
  EXPECT_EQ(sim.witness_events()[0].description, "shuttle: ceiling");
  EXPECT_EQ(shuttle.disarmed_evaluations, 0);
}

INSTANTIATE_TEST_SUITE_P(Integrators, WitnessTest,
                         ::testing::Values(SimulatorConfig::Integrator::kCvodeAdams,
                                           SimulatorConfig::Integrator::kCvodeBdf,
                                           SimulatorConfig::Integrator::kRungeKutta4));

TEST(WitnessTest, SystemsWithoutWitnessesRegisterNoGuards) {
  test::SpringMass mass(1.0, 0.1, 2.0, 1.0, 0.0);
  Simulator sim(mass);
  mass.get_input_port().FixValue(&sim.get_mutable_context(), 0.0);
  sim.AdvanceTo(1.0);
  EXPECT_EQ(sim.integrator().num_guards(), 0);
  EXPECT_TRUE(sim.witness_events().empty());
}

TEST(WitnessTest, NegativeMinimumEventIntervalIsRejected) {
  BouncingBall ball(1.0, 0.0, 0.5);
  SimulatorConfig config;
  config.min_event_interval = -1.0;
  EXPECT_THROW(Simulator(ball, nullptr, config), std::invalid_argument);
}

}  // namespace
}  // namespace slung
