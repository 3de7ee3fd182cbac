#include "systems/baseline/input_shaper.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "systems/framework/diagram_builder.h"
#include "systems/primitives/constant_vector_source.h"
#include "systems/simulation/simulator.h"
#include "tests/common/allocation_counter.h"
#include "tests/common/test_systems.h"

namespace slung {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kOmega = 3.13;  // ≈ √(g/L) for L = 1 m: the payload swing mode

using Design = ShaperImpulses (*)(double, double);

// Outputs f(t) per channel (a trajectory source: no inputs, no state).
class FunctionSource final : public LeafSystem {
 public:
  explicit FunctionSource(std::vector<std::function<double(double)>> f)
      : LeafSystem("source"), f_(std::move(f)) {
    DeclareVectorOutputPort("y", static_cast<int>(f_.size()), &FunctionSource::Calc,
                            DirectFeedthrough::kNo);
  }

 private:
  void Calc(const Context& c, Eigen::VectorXd* y) const {
    for (size_t i = 0; i < f_.size(); ++i) (*y)[i] = f_[i](c.get_time());
  }
  std::vector<std::function<double(double)>> f_;
};

// ẍ = ω²(r − x) − 2ζωẋ: a unit-gain damped mode driven by the reference r.
class Oscillator final : public LeafSystem {
 public:
  Oscillator(double omega, double zeta) : LeafSystem("oscillator"), w_(omega), z_(zeta) {
    DeclareContinuousState(Eigen::Vector2d::Zero());
    DeclareVectorInputPort("r", 1);
    DeclareVectorOutputPort("state", 2, &Oscillator::Calc, DirectFeedthrough::kNo);
  }

 private:
  void DoCalcTimeDerivatives(const Context& c, Eigen::Ref<Eigen::VectorXd> d) const override {
    const auto x = c.get_continuous_state();
    d[0] = x[1];
    d[1] = w_ * w_ * (get_input_port(0).Eval(c)[0] - x[0]) - 2.0 * z_ * w_ * x[1];
  }
  void Calc(const Context& c, Eigen::VectorXd* y) const { *y = c.get_continuous_state(); }
  double w_, z_;
};

double Sum(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return s;
}

TEST(ShaperDesignTest, ImpulsesSumToOneAtHalfPeriods) {
  const Design designs[] = {DesignZvShaper, DesignZvdShaper, DesignZvddShaper};
  for (double zeta : {0.0, 0.1, 0.5}) {
    const double root = std::sqrt(1.0 - zeta * zeta);
    const double k = std::exp(-zeta * kPi / root);
    const double td = 2.0 * kPi / (kOmega * root);
    for (int d = 0; d < 3; ++d) {
      const ShaperImpulses s = designs[d](kOmega, zeta);
      ASSERT_EQ(s.amplitudes.size(), static_cast<size_t>(d + 2));
      EXPECT_NEAR(Sum(s.amplitudes), 1.0, 1e-15);
      for (size_t i = 0; i < s.times.size(); ++i) {
        EXPECT_NEAR(s.times[i], 0.5 * td * static_cast<double>(i), 1e-14);
        EXPECT_GT(s.amplitudes[i], 0.0);
      }
    }
    const ShaperImpulses zv = DesignZvShaper(kOmega, zeta);
    EXPECT_NEAR(zv.amplitudes[1] / zv.amplitudes[0], k, 1e-14);
    const ShaperImpulses zvd = DesignZvdShaper(kOmega, zeta);
    EXPECT_NEAR(zvd.amplitudes[0], 1.0 / ((1 + k) * (1 + k)), 1e-15);
    EXPECT_NEAR(zvd.amplitudes[1], 2.0 * k / ((1 + k) * (1 + k)), 1e-15);
    EXPECT_NEAR(zvd.amplitudes[2], k * k / ((1 + k) * (1 + k)), 1e-15);
  }
  EXPECT_THROW(DesignZvShaper(0.0, 0.1), std::invalid_argument);
  EXPECT_THROW(DesignZvdShaper(1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(DesignZvdShaper(1.0, -0.1), std::invalid_argument);
}

TEST(ShaperDesignTest, NoResidualVibrationAtTheDesignMode) {
  for (double zeta : {0.0, 0.05, 0.3, 0.7}) {
    EXPECT_LT(ResidualVibration(DesignZvShaper(kOmega, zeta), kOmega, zeta), 1e-14);
    EXPECT_LT(ResidualVibration(DesignZvdShaper(kOmega, zeta), kOmega, zeta), 1e-14);
    EXPECT_LT(ResidualVibration(DesignZvddShaper(kOmega, zeta), kOmega, zeta), 1e-14);
  }
  // One unit impulse: the unshaped reference, V = 1 at any mode.
  EXPECT_NEAR(ResidualVibration({{1.0}, {0.0}}, 2.0, 0.1), 1.0, 1e-15);
}

TEST(ShaperDesignTest, UndampedResidualHasClosedForm) {
  // With ζ = 0 the sequences are binomial in e^{iπr}: |(1 + e^{iπr})/2|^n = |cos(πr/2)|^n.
  for (double r = 0.5; r <= 1.5; r += 0.01) {
    const double c = std::abs(std::cos(0.5 * kPi * r));
    EXPECT_NEAR(ResidualVibration(DesignZvShaper(kOmega, 0.0), r * kOmega, 0.0), c, 1e-13);
    EXPECT_NEAR(ResidualVibration(DesignZvdShaper(kOmega, 0.0), r * kOmega, 0.0), c * c, 1e-13);
    EXPECT_NEAR(ResidualVibration(DesignZvddShaper(kOmega, 0.0), r * kOmega, 0.0), c * c * c,
                1e-13);
  }
}

TEST(ShaperDesignTest, ZvdIsFlatInFrequencyAtTheDesignPoint) {
  // V_ZV grows linearly with the frequency error δ, V_ZVD quadratically.
  const double zeta = 0.05;
  auto v = [&](Design d, double delta) {
    return ResidualVibration(d(kOmega, zeta), kOmega * (1.0 + delta), zeta);
  };
  for (double delta : {1e-3, -1e-3}) {
    EXPECT_NEAR(v(DesignZvShaper, 2.0 * delta) / v(DesignZvShaper, delta), 2.0, 0.01);
    EXPECT_NEAR(v(DesignZvdShaper, 2.0 * delta) / v(DesignZvdShaper, delta), 4.0, 0.02);
    EXPECT_NEAR(v(DesignZvddShaper, 2.0 * delta) / v(DesignZvddShaper, delta), 8.0, 0.05);
  }
}

TEST(ShaperDesignTest, FrequencyInsensitivity) {
  for (double zeta : {0.0, 0.05}) {
    const ShaperImpulses zv = DesignZvShaper(kOmega, zeta);
    const ShaperImpulses zvd = DesignZvdShaper(kOmega, zeta);
    const ShaperImpulses zvdd = DesignZvddShaper(kOmega, zeta);
    for (double r = 0.80; r <= 1.2 + 1e-12; r += 0.005) {
      const double w = r * kOmega;
      // ZVD keeps the residual below 5 % within ±14 % of the design frequency ...
      if (std::abs(r - 1.0) <= 0.14) {
        EXPECT_LE(ResidualVibration(zvd, w, zeta), 0.05) << r;
      }
      // ... ZVDD within ±20 % ...
      EXPECT_LE(ResidualVibration(zvdd, w, zeta), 0.05) << r;
      // ... and ZVD always beats ZV away from the design point.
      if (std::abs(r - 1.0) > 1e-9) {
        EXPECT_LT(ResidualVibration(zvd, w, zeta), ResidualVibration(zv, w, zeta)) << r;
      }
    }
  }
  // ±20 % is beyond ZVD's 5 % band: V = cos²(0.4π) ≈ 9.5 % (undamped).
  const double edge = std::pow(std::cos(0.4 * kPi), 2);
  EXPECT_NEAR(ResidualVibration(DesignZvdShaper(kOmega, 0.0), 0.8 * kOmega, 0.0), edge, 1e-13);
  EXPECT_GT(edge, 0.05);
}

TEST(ShaperDesignTest, SamplePeriodDividesImpulseTimes) {
  const ShaperImpulses zvd = DesignZvdShaper(kOmega, 0.05);
  const double h = SuggestShaperSamplePeriod(zvd, 0.01);
  EXPECT_LE(h, 0.01);
  EXPECT_GT(h, 0.009);
  for (double t : zvd.times) EXPECT_NEAR(t / h, std::round(t / h), 1e-9);
  EXPECT_EQ(SuggestShaperSamplePeriod({{1.0}, {0.0}}, 0.02), 0.02);
  EXPECT_EQ(SuggestShaperSamplePeriod({{0.5, 0.5}, {0.1, 0.1 * std::sqrt(2.0)}}, 0.02), 0.02);
}

// After the last impulse the mode decays freely; its envelope is V times that of an unshaped
// unit step applied at t_n (the normalisation of V's e^{−ζω t_n} factor), e^{−ζω(t−t_n)}/√(1−ζ²).
// Simulate the InputShaper feeding the mode and compare.
double SimulatedResidual(const ShaperImpulses& impulses, double omega, double zeta) {
  DiagramBuilder builder;
  auto* source = builder.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Ones(1));
  auto* shaper = builder.AddSystem<InputShaper>(
      1, impulses, SuggestShaperSamplePeriod(impulses, 0.01), Eigen::VectorXd::Zero(1));
  auto* mode = builder.AddSystem<Oscillator>(omega, zeta);
  builder.Connect(source->get_output_port(), shaper->get_input_port());
  builder.Connect(shaper->get_output_port(), mode->get_input_port());
  auto diagram = builder.Build();
  SimulatorConfig config;
  config.integrator = SimulatorConfig::Integrator::kRungeKutta4;
  config.rk4_step_size = 1e-3;
  Simulator sim(*diagram, nullptr, config);
  const double wd = omega * std::sqrt(1.0 - zeta * zeta);
  double worst = 0.0, sum = 0.0;
  const int n = 5;
  for (int i = 0; i < n; ++i) {
    const double t = impulses.times.back() + 1.0 + 0.37 * i;
    sim.AdvanceTo(t);
    const auto x = diagram->GetSubsystemContext(*mode, sim.get_context()).get_continuous_state();
    const double e = x[0] - 1.0;
    const double envelope = std::hypot(e, (x[1] + zeta * omega * e) / wd);
    const double unshaped =
        std::exp(-zeta * omega * (t - impulses.times.back())) / std::sqrt(1.0 - zeta * zeta);
    const double ratio = envelope / unshaped;
    sum += ratio;
    worst = std::max(worst, std::abs(ratio - sum / (i + 1)));
  }
  EXPECT_LT(worst, 1e-6) << "envelope ratio not constant: not a free decay";
  return sum / n;
}

TEST(InputShaperSimulationTest, ShapedStepMatchesResidualFormula) {
  const double zeta = 0.05;
  const Design designs[] = {DesignZvShaper, DesignZvdShaper};
  for (Design design : designs) {
    const ShaperImpulses impulses = design(kOmega, zeta);
    for (double r : {0.8, 1.0, 1.2}) {
      const double predicted = ResidualVibration(impulses, r * kOmega, zeta);
      EXPECT_NEAR(SimulatedResidual(impulses, r * kOmega, zeta), predicted, 1e-8)
          << "frequency ratio " << r;
    }
  }
  EXPECT_NEAR(SimulatedResidual({{1.0}, {0.0}}, kOmega, zeta), 1.0, 1e-8);
}

struct ShaperRun {
  std::unique_ptr<Diagram> diagram;
  const InputShaper* shaper;
  std::unique_ptr<Simulator> sim;
  Eigen::VectorXd Output() const {
    return shaper->get_output_port().Eval(
        diagram->GetSubsystemContext(*shaper, sim->get_context()));
  }
};

ShaperRun MakeShaperRun(std::vector<std::function<double(double)>> f, ShaperImpulses impulses,
                        double period, const Eigen::VectorXd& initial = Eigen::VectorXd()) {
  const int n = static_cast<int>(f.size());
  DiagramBuilder builder;
  auto* source = builder.AddSystem<FunctionSource>(std::move(f));
  auto* shaper = builder.AddSystem<InputShaper>(n, std::move(impulses), period, initial);
  auto* integrator = builder.AddSystem<test::IntegratorBlock>(n, 0.0, "integral");
  builder.Connect(source->get_output_port(), shaper->get_input_port());
  builder.Connect(shaper->get_output_port(), integrator->get_input_port());
  ShaperRun run{builder.Build(), shaper, nullptr};
  SimulatorConfig config;
  config.integrator = SimulatorConfig::Integrator::kRungeKutta4;
  config.rk4_step_size = 1e-2;
  run.sim = std::make_unique<Simulator>(*run.diagram, nullptr, config);
  return run;
}

TEST(InputShaperTest, DelaysARampExactly) {
  // Delays not multiples of the sample period; the run wraps the ring buffer many times.
  const ShaperImpulses impulses{{0.5, 0.3, 0.2}, {0.0, 0.123, 0.4567}};
  const Eigen::Vector2d before(-1.0, 4.0);
  auto ramp0 = [](double t) { return 0.5 + 2.0 * t; };
  auto ramp1 = [](double t) { return 3.0 - 0.7 * t; };
  ShaperRun run = MakeShaperRun({ramp0, ramp1}, impulses, 0.05, before);
  EXPECT_LT(run.shaper->history_length(), 15);
  for (double t = 0.0; t <= 5.0; t += 0.0173) {
    run.sim->AdvanceTo(t);
    Eigen::Vector2d expected = Eigen::Vector2d::Zero();
    for (size_t i = 0; i < 3; ++i) {
      const double s = t - impulses.times[i];
      const Eigen::Vector2d u = s < 0.0 ? before : Eigen::Vector2d(ramp0(s), ramp1(s));
      expected += impulses.amplitudes[i] * u;
    }
    const Eigen::VectorXd y = run.Output();
    EXPECT_NEAR(y[0], expected[0], 1e-12) << "t = " << t;
    EXPECT_NEAR(y[1], expected[1], 1e-12) << "t = " << t;
  }
}

TEST(InputShaperTest, SmoothInputErrorIsSecondOrderInSamplePeriod) {
  // |ũ − u| ≤ h²/8 max|ü| for linear interpolation; halving h quarters the worst error.
  const ShaperImpulses impulses{{0.25, 0.5, 0.25}, {0.0, 0.4, 0.8}};
  auto u = [](double t) { return std::sin(2.0 * t); };
  double previous = 0.0;
  for (double h : {0.04, 0.02, 0.01}) {
    ShaperRun run = MakeShaperRun({u}, impulses, h, Eigen::VectorXd::Constant(1, 0.0));
    double worst = 0.0;
    for (double t = 1.0; t <= 4.0; t += 0.0137) {
      run.sim->AdvanceTo(t);
      double expected = 0.0;
      for (size_t i = 0; i < 3; ++i) expected += impulses.amplitudes[i] * u(t - impulses.times[i]);
      worst = std::max(worst, std::abs(run.Output()[0] - expected));
    }
    EXPECT_LE(worst, h * h / 8.0 * 4.0 + 1e-12) << "h = " << h;
    if (previous > 0.0) {
      EXPECT_GT(previous / worst, 3.0) << "h = " << h;
    }
    previous = worst;
  }
}

TEST(InputShaperTest, WithoutInitialInputStartsAtRestAtTheFirstValue) {
  ShaperRun run = MakeShaperRun({[](double) { return 2.0; }}, DesignZvdShaper(kOmega, 0.05), 0.01);
  for (double t : {0.0, 0.3, 1.0, 2.5}) {
    run.sim->AdvanceTo(t);
    EXPECT_NEAR(run.Output()[0], 2.0, 1e-14) << t;
  }
}

TEST(InputShaperTest, InitialInputCanBeSetPerContext) {
  const ShaperImpulses zv = DesignZvShaper(kOmega, 0.0);  // [1/2, 1/2] at [0, T/2]
  ShaperRun run =
      MakeShaperRun({[](double) { return 1.0; }}, zv, 0.01, Eigen::VectorXd::Constant(1, 0.0));
  Context& shaper_context =
      run.diagram->GetMutableSubsystemContext(*run.shaper, &run.sim->get_mutable_context());
  run.shaper->SetInitialInput(&shaper_context, Eigen::VectorXd::Constant(1, -3.0));
  run.sim->AdvanceTo(0.5 * zv.times[1]);
  EXPECT_NEAR(run.Output()[0], 0.5 * 1.0 + 0.5 * -3.0, 1e-14);
  run.sim->AdvanceTo(2.0 * zv.times[1]);
  EXPECT_NEAR(run.Output()[0], 1.0, 1e-14);
  EXPECT_THROW(run.shaper->SetInitialInput(&shaper_context, Eigen::VectorXd::Zero(2)),
               std::invalid_argument);
}

TEST(InputShaperTest, FeedthroughOnlyWhenAnImpulseIsYoungerThanOneSample) {
  const InputShaper immediate(1, DesignZvShaper(kOmega, 0.1), 0.01);
  EXPECT_TRUE(immediate.get_output_port().direct_feedthrough());
  // A pure delay of 0.5 s sampled at 0.1 s reads only the history ...
  const ShaperImpulses delay{{1.0}, {0.5}};
  const InputShaper delayed(1, delay, 0.1);
  EXPECT_FALSE(delayed.get_output_port().direct_feedthrough());
  // ... and still delays a ramp exactly.
  ShaperRun run = MakeShaperRun({[](double t) { return 3.0 * t; }}, delay, 0.1,
                                Eigen::VectorXd::Constant(1, 0.0));
  for (double t : {0.2, 0.55, 1.234, 3.0}) {
    run.sim->AdvanceTo(t);
    EXPECT_NEAR(run.Output()[0], t < 0.5 ? 0.0 : 3.0 * (t - 0.5), 1e-12) << t;
  }
}

TEST(InputShaperTest, OutputDoesNotAllocate) {
  if (!test::kAllocationCounting) GTEST_SKIP() << "allocation counting disabled (sanitizer)";
  ShaperRun run = MakeShaperRun({[](double t) { return t; }, [](double t) { return -t; }},
                                DesignZvdShaper(kOmega, 0.05), 0.01, Eigen::Vector2d(0.0, 0.0));
  // Before the start (pre-history), on a sampling instant and between samples.
  for (double t : {0.0, 0.5037, 1.5, 2.0071}) {
    run.sim->AdvanceTo(t);
    const Context& c = run.diagram->GetSubsystemContext(*run.shaper, run.sim->get_context());
    run.Output();
    const long before = test::AllocationCount();
    double sum = 0.0;
    for (int i = 0; i < 100; ++i) {
      run.sim->get_mutable_context().Invalidate();
      sum += run.shaper->get_output_port().Eval(c)[0];
    }
    EXPECT_EQ(test::AllocationCount(), before) << "t = " << t;
    EXPECT_TRUE(std::isfinite(sum));
  }
}

TEST(InputShaperTest, RejectsBadConstruction) {
  EXPECT_THROW(InputShaper(0, DesignZvShaper(1.0, 0.0), 0.01), std::invalid_argument);
  EXPECT_THROW(InputShaper(1, ShaperImpulses{}, 0.01), std::invalid_argument);
  EXPECT_THROW(InputShaper(1, ShaperImpulses{{0.5, 0.5}, {0.3, 0.1}}, 0.01), std::invalid_argument);
  EXPECT_THROW(InputShaper(1, ShaperImpulses{{1.0}, {-0.1}}, 0.01), std::invalid_argument);
  EXPECT_THROW(InputShaper(1, DesignZvShaper(1.0, 0.0), 0.0), std::invalid_argument);
  EXPECT_THROW(InputShaper(2, DesignZvShaper(1.0, 0.0), 0.01, Eigen::VectorXd::Zero(3)),
               std::invalid_argument);
}

}  // namespace
}  // namespace slung
