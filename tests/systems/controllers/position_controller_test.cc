// PositionController: one evaluation of the law per context change, sliced into the ports.
#include "systems/controllers/position_controller.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <utility>

#include "systems/baseline/sliding_mode_controller.h"
#include "systems/plant/slung_load_dynamics.h"
#include "tests/common/allocation_counter.h"

namespace slung {
namespace {

// A law whose every output entry is distinct and depends on all three inputs; counts calls.
class CountingLaw final : public PositionControlLaw {
 public:
  CountingLaw() : PositionControlLaw(ControllerModel{}, "CountingLaw") {}
  void Compute(const StateVector& x, const ReferenceSample& ref, double m_hat,
               PositionControlOutput* out) const override {
    ++*calls;
    const double base = x(0) + ref.position.x() + m_hat;
    out->thrust = base;
    for (int i = 0; i < 9; ++i) out->desired_attitude.data()[i] = base + 1 + i;
    out->u_q = Eigen::Vector3d(base + 10, base + 11, base + 12);
    out->force = Eigen::Vector3d(base + 13, base + 14, base + 15);
    out->u_l = Eigen::Vector2d(base + 16, base + 17);
    out->surface = Eigen::Vector3d(base + 18, base + 19, base + 20);
  }
  std::unique_ptr<PositionControlLaw> Clone() const override {
    return std::make_unique<CountingLaw>(*this);
  }
  std::shared_ptr<int> calls = std::make_shared<int>(0);
};

struct Fixture {
  explicit Fixture(PositionController::LawSignal signal) {
    auto law = std::make_unique<CountingLaw>();
    calls = law->calls;
    block = std::make_unique<PositionController>(std::move(law), signal);
    context = block->CreateDefaultContext();
    Eigen::VectorXd x = Eigen::VectorXd::Zero(SlungLoadState::kSize);
    x(0) = 1.0;
    block->GetInputPort("state").FixValue(context.get(), x);
    Eigen::VectorXd r = Eigen::VectorXd::Zero(9);
    r(0) = 2.0;
    block->GetInputPort("reference").FixValue(context.get(), r);
    block->GetInputPort("mass_estimate").FixValue(context.get(), 0.5);
  }
  Eigen::VectorXd Out(const char* name) const { return block->GetOutputPort(name).Eval(*context); }
  std::shared_ptr<int> calls;
  std::unique_ptr<PositionController> block;
  std::unique_ptr<Context> context;
};

TEST(PositionControllerTest, EveryOutputIsASliceOfOneEvaluation) {
  Fixture f(PositionController::LawSignal::kSwingCommand);
  EXPECT_EQ(f.block->num_output_ports(), 5);
  const char* names[] = {"thrust", "desired_attitude", "u_q", "force", "u_l"};
  const int sizes[] = {1, 9, 3, 3, 2};
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(f.block->get_output_port(i).name(), names[i]);
    EXPECT_EQ(f.block->get_output_port(i).size(), sizes[i]);
    EXPECT_TRUE(f.block->get_output_port(i).direct_feedthrough());
  }
  EXPECT_THROW(f.block->GetOutputPort("packed"), std::out_of_range);
  EXPECT_THROW(f.block->GetOutputPort("surface"), std::out_of_range);
  // base = 1 + 2 + 0.5; the entries follow the law's output struct in order.
  int k = 0;
  for (const char* name : names) {
    const Eigen::VectorXd v = f.Out(name);
    for (int i = 0; i < v.size(); ++i, ++k) EXPECT_EQ(v(i), 3.5 + k) << name << " " << i;
  }
  EXPECT_EQ(*f.calls, 1);
}

TEST(PositionControllerTest, LawRunsAgainOnlyAfterTheContextChanges) {
  Fixture f(PositionController::LawSignal::kSurface);
  EXPECT_EQ(f.block->get_output_port(4).name(), "surface");
  EXPECT_EQ(f.Out("surface"), Eigen::Vector3d(21.5, 22.5, 23.5));
  EXPECT_EQ(f.Out("thrust")(0), 3.5);
  EXPECT_EQ(*f.calls, 1);
  f.block->GetInputPort("mass_estimate").FixValue(f.context.get(), 1.5);
  EXPECT_EQ(f.Out("force")(0), 17.5);
  EXPECT_EQ(f.Out("u_q")(2), 16.5);
  EXPECT_EQ(*f.calls, 2);
  f.context->SetTime(1.0);
  EXPECT_EQ(f.Out("thrust")(0), 4.5);
  EXPECT_EQ(*f.calls, 3);
}

TEST(PositionControllerTest, RejectsANullLaw) {
  EXPECT_THROW(PositionController(nullptr, PositionController::LawSignal::kSurface),
               std::invalid_argument);
}

TEST(SlidingModeControllerTest, BlockOutputsAreTheLaw) {
  SlidingModeGains gains;
  gains.swing_rate = 0.2;
  gains.swing_angle = 0.5;
  SlidingModeController c(ControllerModel{}, gains);
  EXPECT_EQ(c.num_output_ports(), 5);
  EXPECT_EQ(c.gains().swing_rate, 0.2);
  auto context = c.CreateDefaultContext();
  const PositionControlLaw::StateVector x =
      SlungLoadDynamics::MakeState(Eigen::Vector3d(-0.3, 0.4, 1.1), Eigen::Vector3d(0.2, -0.3, 0.1),
                                   SlungLoadDynamics::SwingVector(-0.1, 0.15, 0.2, -0.3));
  ReferenceSample ref;
  ref.position = Eigen::Vector3d(0.5, 0.5, 1.0);
  ref.velocity = Eigen::Vector3d(0.1, 0.0, -0.1);
  ref.acceleration = Eigen::Vector3d(0.0, 0.2, 0.1);
  Eigen::VectorXd r(9);
  r << ref.position, ref.velocity, ref.acceleration;
  c.GetInputPort("state").FixValue(context.get(), x);
  c.GetInputPort("reference").FixValue(context.get(), r);
  c.GetInputPort("mass_estimate").FixValue(context.get(), 0.4);
  PositionControlOutput law;
  c.law().Compute(x, ref, 0.4, &law);
  const Eigen::Matrix<double, 9, 1> attitude =
      Eigen::Map<const Eigen::Matrix<double, 9, 1>>(law.desired_attitude.data());
  const std::pair<const char*, Eigen::VectorXd> expected[] = {
      {"thrust", Eigen::VectorXd::Constant(1, law.thrust)},
      {"desired_attitude", attitude},
      {"u_q", law.u_q},
      {"force", law.force},
      {"surface", law.surface}};
  for (const auto& [name, value] : expected) {
    EXPECT_EQ(c.GetOutputPort(name).Eval(*context), value) << name;
  }
}

TEST(PositionControllerTest, EvaluatingTheOutputsDoesNotAllocate) {
  if (!test::kAllocationCounting) GTEST_SKIP() << "allocation counting disabled";
  SlidingModeController c(ControllerModel{}, SlidingModeGains{});
  auto context = c.CreateDefaultContext();
  c.GetInputPort("state").FixValue(
      context.get(),
      SlungLoadDynamics::MakeState(Eigen::Vector3d(0.1, 0.2, 0.3), Eigen::Vector3d::Zero(),
                                   SlungLoadDynamics::SwingVector::Zero()));
  c.GetInputPort("reference").FixValue(context.get(), Eigen::VectorXd::Zero(9));
  c.GetInputPort("mass_estimate").FixValue(context.get(), 0.5);
  for (int i = 0; i < c.num_output_ports(); ++i) c.get_output_port(i).Eval(*context);
  double sink = 0.0;
  const long before = test::AllocationCount();
  for (int k = 0; k < 20; ++k) {
    context->SetTime(0.1 * k);
    for (int i = 0; i < c.num_output_ports(); ++i) sink += c.get_output_port(i).Eval(*context)(0);
  }
  EXPECT_EQ(test::AllocationCount() - before, 0);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace slung
