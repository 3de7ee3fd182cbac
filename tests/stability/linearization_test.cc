// Linearize against systems whose Jacobians are known in closed form.
#include "stability/linearization.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "systems/framework/diagram_builder.h"
#include "systems/primitives/adder.h"
#include "systems/primitives/gain.h"
#include "tests/common/test_systems.h"

namespace slung {
namespace {

constexpr double kTol = 1e-8;

double MaxAbs(const Eigen::MatrixXd& m) { return m.size() == 0 ? 0.0 : m.cwiseAbs().maxCoeff(); }

// A damped pendulum with a torque input acting through cos θ, so A and B depend on the
// operating point: θ̇ = ω, ω̇ = −(g/l) sin θ − c ω + cos θ · u. Output "energy-like" y =
// [θ ω, u ω] (direct feedthrough) to exercise C and D.
class Pendulum final : public LeafSystem {
 public:
  static constexpr double kGOverL = 9.81;
  static constexpr double kDamping = 0.3;
  Pendulum() : LeafSystem("pendulum") {
    DeclareContinuousState(Eigen::Vector2d(0.7, -0.4));
    DeclareVectorInputPort("u", 1);
    DeclareVectorOutputPort("y", 2, &Pendulum::CalcY, DirectFeedthrough::kYes);
  }

 private:
  void DoCalcTimeDerivatives(const Context& c, Eigen::Ref<Eigen::VectorXd> d) const override {
    const auto x = c.get_continuous_state();
    const double u = get_input_port(0).Eval(c)(0);
    d(0) = x(1);
    d(1) = -kGOverL * std::sin(x(0)) - kDamping * x(1) + std::cos(x(0)) * u;
  }
  void CalcY(const Context& c, Eigen::VectorXd* y) const {
    const auto x = c.get_continuous_state();
    const double u = get_input_port(0).Eval(c)(0);
    *y << x(0) * x(1), u * x(1);
  }
};

// Large state values: f = [x0² / 1000, x0 x1] at x = (2000, −3500), so the step must scale
// with |x| (an absolute 1e-6 step would lose ~7 digits to round-off).
class LargeValues final : public LeafSystem {
 public:
  LargeValues() : LeafSystem("large") { DeclareContinuousState(Eigen::Vector2d(2000.0, -3500.0)); }

 private:
  void DoCalcTimeDerivatives(const Context& c, Eigen::Ref<Eigen::VectorXd> d) const override {
    const auto x = c.get_continuous_state();
    d(0) = x(0) * x(0) / 1000.0;
    d(1) = x(0) * x(1);
  }
};

// A point on the unit circle driven to θ = 0 (θ̇ = −sin θ on the circle) with a radial pull
// of rate μ off it: ẋ = −x₂ J x + μ (1 − |x|²) x, J the 90° rotation. At x = (1, 0):
// A = diag(−2μ, −1); the −2μ mode is off the circle, the on-circle linearisation is −1.
class CircleFlow final : public LeafSystem {
 public:
  explicit CircleFlow(double mu) : LeafSystem("circle"), mu_(mu) {
    DeclareContinuousState(Eigen::Vector2d(1.0, 0.0));
  }

 private:
  void DoCalcTimeDerivatives(const Context& c, Eigen::Ref<Eigen::VectorXd> d) const override {
    const Eigen::Vector2d x = c.get_continuous_state();
    const Eigen::Vector2d jx(-x(1), x(0));
    d = -x(1) * jx + mu_ * (1.0 - x.squaredNorm()) * x;
  }
  double mu_;
};

TEST(LinearizeTest, SpringMassLeaf) {
  const double m = 2.0, c = 0.5, k = 8.0;
  test::SpringMass plant(m, c, k, 0.3, -0.2);
  auto context = plant.CreateDefaultContext();
  plant.get_input_port(0).FixValue(context.get(), 1.5);
  LinearizationOptions options;
  options.outputs = true;
  const LinearModel lin = Linearize(plant, *context, options);
  Eigen::Matrix2d a;
  a << 0, 1, -k / m, -c / m;
  EXPECT_LT(MaxAbs(lin.a - a), kTol) << lin.a;
  ASSERT_EQ(lin.b.rows(), 2);
  ASSERT_EQ(lin.b.cols(), 1);
  EXPECT_LT(MaxAbs(lin.b - Eigen::Vector2d(0, 1 / m)), kTol);
  EXPECT_LT(MaxAbs(lin.c - Eigen::Matrix2d::Identity()), kTol);
  EXPECT_LT(MaxAbs(lin.d), kTol);
  // The operating point and f there (not an equilibrium).
  EXPECT_EQ(lin.x0, Eigen::Vector2d(0.3, -0.2));
  EXPECT_EQ(lin.u0(0), 1.5);
  EXPECT_NEAR(lin.xdot0(0), -0.2, 1e-15);
  EXPECT_NEAR(lin.xdot0(1), (1.5 - c * -0.2 - k * 0.3) / m, 1e-15);
  EXPECT_EQ(lin.input_offsets, (std::vector<int>{0, 1}));
  EXPECT_EQ(lin.output_offsets, (std::vector<int>{0, 2}));
}

TEST(LinearizeTest, NonlinearPendulumAtANonEquilibriumPoint) {
  Pendulum p;
  auto context = p.CreateDefaultContext();
  const double u = 0.8;
  p.get_input_port(0).FixValue(context.get(), u);
  LinearizationOptions options;
  options.outputs = true;
  const LinearModel lin = Linearize(p, *context, options);
  const double th = 0.7, w = -0.4;
  Eigen::Matrix2d a;
  a << 0, 1, -Pendulum::kGOverL * std::cos(th) - std::sin(th) * u, -Pendulum::kDamping;
  EXPECT_LT(MaxAbs(lin.a - a), kTol) << lin.a - a;
  EXPECT_LT(MaxAbs(lin.b - Eigen::Vector2d(0, std::cos(th))), kTol);
  Eigen::Matrix2d cc;
  cc << w, th, 0, u;
  EXPECT_LT(MaxAbs(lin.c - cc), kTol) << lin.c;
  EXPECT_LT(MaxAbs(lin.d - Eigen::Vector2d(0, w)), kTol);
}

TEST(LinearizeTest, StepScalesWithTheStateMagnitude) {
  LargeValues s;
  auto context = s.CreateDefaultContext();
  const LinearModel lin = Linearize(s, *context);
  Eigen::Matrix2d a;
  a << 2 * 2000.0 / 1000.0, 0, -3500.0, 2000.0;
  // Relative accuracy: the entries are O(1e3).
  EXPECT_LT(MaxAbs(lin.a - a) / MaxAbs(a), kTol) << lin.a - a;
  EXPECT_EQ(lin.b.cols(), 0);  // no inputs
  EXPECT_TRUE(lin.input_offsets.empty());
}

// Spring-mass with PD + integral feedback around it and the reference as an exported input:
//   u = r − k_p x − k_d v − k_i ξ,  ξ̇ = x.
struct FeedbackDiagram {
  std::unique_ptr<Diagram> diagram;
  int mass_offset = 0;
  int integrator_offset = 0;
};

constexpr double kM = 1.5, kC = 0.2, kK = 4.0, kKp = 3.0, kKd = 1.2, kKi = 0.7;

FeedbackDiagram BuildFeedbackDiagram() {
  DiagramBuilder builder;
  auto* integrator = builder.AddSystem<test::IntegratorBlock>(1, 0.25, "integral");
  auto* mass = builder.AddSystem<test::SpringMass>(kM, kC, kK, 0.1, 0.05);
  Eigen::MatrixXd pd(1, 2);
  pd << -kKp, -kKd;
  auto* pd_gain = builder.AddSystem<Gain>(pd, "pd");
  Eigen::MatrixXd select(1, 2);
  select << 1, 0;
  auto* pick_x = builder.AddSystem<Gain>(select, "pick_x");
  auto* ki_gain = builder.AddSystem<Gain>(-kKi, 1, "ki");
  auto* sum = builder.AddSystem<Adder>(3, 1, "sum");
  builder.Connect(mass->get_output_port(), pd_gain->get_input_port());
  builder.Connect(mass->get_output_port(), pick_x->get_input_port());
  builder.Connect(pick_x->get_output_port(), integrator->get_input_port());
  builder.Connect(integrator->get_output_port(), ki_gain->get_input_port());
  builder.ExportInput(sum->GetInputPort("u0"), "reference");
  builder.Connect(pd_gain->get_output_port(), sum->GetInputPort("u1"));
  builder.Connect(ki_gain->get_output_port(), sum->GetInputPort("u2"));
  builder.Connect(sum->get_output_port(), mass->get_input_port());
  builder.ExportOutput(mass->get_output_port(), "state");
  FeedbackDiagram out;
  out.diagram = builder.Build("feedback");
  out.mass_offset = out.diagram->continuous_state_offset(out.diagram->GetSubsystemIndex(*mass));
  out.integrator_offset =
      out.diagram->continuous_state_offset(out.diagram->GetSubsystemIndex(*integrator));
  return out;
}

TEST(LinearizeTest, DiagramWithFeedbackAndAnExportedInput) {
  FeedbackDiagram fb = BuildFeedbackDiagram();
  const Diagram& d = *fb.diagram;
  auto context = d.CreateDefaultContext();
  d.get_input_port(0).FixValue(context.get(), 0.4);
  LinearizationOptions options;
  options.outputs = true;
  const LinearModel lin = Linearize(d, *context, options);
  ASSERT_EQ(lin.a.rows(), 3);
  // Expected A, B, C in the diagram's state order.
  const int x = fb.mass_offset, v = fb.mass_offset + 1, xi = fb.integrator_offset;
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  a(x, v) = 1;
  a(v, x) = -(kK + kKp) / kM;
  a(v, v) = -(kC + kKd) / kM;
  a(v, xi) = -kKi / kM;
  a(xi, x) = 1;
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  b(v) = 1 / kM;
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(2, 3);
  c(0, x) = 1;
  c(1, v) = 1;
  EXPECT_LT(MaxAbs(lin.a - a), kTol) << lin.a;
  EXPECT_LT(MaxAbs(lin.b - b), kTol) << lin.b;
  EXPECT_LT(MaxAbs(lin.c - c), kTol) << lin.c;
  EXPECT_LT(MaxAbs(lin.d), kTol);
  // Eigenvalues of the closed loop equal the roots of m s³ + (c + k_d) s² + (k + k_p) s + k_i.
  const Eigen::VectorXcd ev = lin.a.eigenvalues();
  for (int i = 0; i < 3; ++i) {
    const std::complex<double> s = ev(i);
    const std::complex<double> p = kM * s * s * s + (kC + kKd) * s * s + (kK + kKp) * s + kKi;
    EXPECT_LT(std::abs(p), 1e-7) << s;
  }
}

TEST(LinearizeTest, HeldStatesGiveTheSubBlock) {
  FeedbackDiagram fb = BuildFeedbackDiagram();
  const Diagram& d = *fb.diagram;
  auto context = d.CreateDefaultContext();
  d.get_input_port(0).FixValue(context.get(), 0.0);
  const LinearModel full = Linearize(d, *context);
  LinearizationOptions options;
  options.state_indices = StateIndicesExcept(3, {fb.integrator_offset});
  const LinearModel held = Linearize(d, *context, options);
  ASSERT_EQ(held.a.rows(), 2);
  EXPECT_EQ(held.state_indices, options.state_indices);
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      EXPECT_NEAR(held.a(i, j), full.a(held.state_indices[i], held.state_indices[j]), 1e-12);
    }
    EXPECT_NEAR(held.b(i, 0), full.b(held.state_indices[i], 0), 1e-12);
  }
  // With ξ held, the mass sees PD feedback only: A = [[0, 1], [−(k+k_p)/m, −(c+k_d)/m]].
  Eigen::Matrix2d a;
  a << 0, 1, -(kK + kKp) / kM, -(kC + kKd) / kM;
  EXPECT_LT(MaxAbs(held.a - a), kTol);
  EXPECT_EQ(StateIndicesExcept(5, {0, 3}), (std::vector<int>{1, 2, 4}));
}

TEST(LinearizeTest, LeavesTheContextUnchanged) {
  FeedbackDiagram fb = BuildFeedbackDiagram();
  const Diagram& d = *fb.diagram;
  auto context = d.CreateDefaultContext();
  context->SetTime(1.25);
  d.get_input_port(0).FixValue(context.get(), 0.4);
  const Eigen::VectorXd x_before = context->get_continuous_state();
  Eigen::VectorXd y_before = d.get_output_port(0).Eval(*context);
  Linearize(d, *context);
  EXPECT_EQ(Eigen::VectorXd(context->get_continuous_state()), x_before);
  EXPECT_EQ(context->get_time(), 1.25);
  EXPECT_EQ(d.get_input_port(0).Eval(*context)(0), 0.4);
  EXPECT_EQ(d.get_output_port(0).Eval(*context), y_before);
}

TEST(LinearizeTest, CoordinatesOnAnInvariantManifold) {
  // 2μ ≠ 1, so the radial and tangential modes differ (with 2μ = 1, A = −I and every
  // direction would be invariant).
  for (double mu : {0.25, 5.0, 50.0}) {
    CircleFlow s(mu);
    auto context = s.CreateDefaultContext();
    const LinearModel full = Linearize(s, *context);
    EXPECT_LT(MaxAbs(full.a - Eigen::Vector2d(-2 * mu, -1).asDiagonal().toDenseMatrix()),
              kTol * mu);
    // Tangent of x = (cos θ, sin θ) at θ = 0: the radial rate μ must not enter.
    double residual = -1;
    const LinearModel on_circle = ExpressInCoordinates(full, Eigen::Vector2d(0, 1), &residual);
    ASSERT_EQ(on_circle.a.rows(), 1);
    EXPECT_NEAR(on_circle.a(0, 0), -1.0, kTol);
    EXPECT_LT(residual, kTol);
    // A direction that is not tangent to an invariant manifold shows up in the residual.
    ExpressInCoordinates(full, Eigen::Vector2d(1, 1).normalized(), &residual);
    EXPECT_GT(residual, 0.1);
  }
}

TEST(LinearizeTest, CoordinatesCarryInputsAndOutputs) {
  test::SpringMass plant(2.0, 0.5, 8.0, 0.0, 0.0);
  auto context = plant.CreateDefaultContext();
  plant.get_input_port(0).FixValue(context.get(), 0.0);
  LinearizationOptions options;
  options.outputs = true;
  const LinearModel lin = Linearize(plant, *context, options);
  // z = (x, v) scaled by 2 and 3: A_z = S⁻¹ A S, B_z = S⁻¹ B, C_z = C S.
  const Eigen::Matrix2d s = Eigen::Vector2d(2, 3).asDiagonal();
  const LinearModel z = ExpressInCoordinates(lin, s);
  EXPECT_LT(MaxAbs(z.a - s.inverse() * lin.a * s), 1e-12);
  EXPECT_LT(MaxAbs(z.b - s.inverse() * lin.b), 1e-12);
  EXPECT_LT(MaxAbs(z.c - lin.c * s), 1e-12);
}

TEST(LinearizeTest, RejectsBadArguments) {
  test::SpringMass plant(1.0, 0.0, 1.0, 0.0, 0.0);
  test::SpringMass other(1.0, 0.0, 1.0, 0.0, 0.0);
  auto context = plant.CreateDefaultContext();
  plant.get_input_port(0).FixValue(context.get(), 0.0);
  LinearizationOptions bad_index;
  bad_index.state_indices = {0, 2};
  EXPECT_THROW(Linearize(plant, *context, bad_index), std::invalid_argument);
  LinearizationOptions repeated;
  repeated.state_indices = {1, 1};
  EXPECT_THROW(Linearize(plant, *context, repeated), std::invalid_argument);
  LinearizationOptions zero_step;
  zero_step.relative_step = 0.0;
  EXPECT_THROW(Linearize(plant, *context, zero_step), std::invalid_argument);
  EXPECT_THROW(Linearize(other, *context), std::logic_error);
  // An input without a value.
  auto unfixed = plant.CreateDefaultContext();
  EXPECT_THROW(Linearize(plant, *unfixed), std::logic_error);
  const LinearModel lin = Linearize(plant, *context);
  EXPECT_THROW(ExpressInCoordinates(lin, Eigen::MatrixXd::Zero(3, 1)), std::invalid_argument);
  EXPECT_THROW(ExpressInCoordinates(lin, Eigen::MatrixXd::Zero(2, 1)), std::invalid_argument);
}

}  // namespace
}  // namespace slung
