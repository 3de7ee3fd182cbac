#include "systems/framework/diagram.h"

#include <gtest/gtest.h>

#include "systems/framework/diagram_builder.h"
#include "systems/primitives/adder.h"
#include "systems/primitives/constant_vector_source.h"
#include "systems/primitives/gain.h"
#include "tests/common/test_systems.h"

namespace slung {
namespace {

std::unique_ptr<Diagram> SpringMassLoop(double kp, double kd) {
  DiagramBuilder builder;
  auto* mass = builder.AddSystem<test::SpringMass>(2.0, 0.3, 5.0, 1.0, -0.5);
  Eigen::MatrixXd k(1, 2);
  k << -kp, -kd;
  auto* gain = builder.AddSystem<Gain>(k, "feedback");
  builder.Connect(mass->get_output_port(), gain->get_input_port());
  builder.Connect(gain->get_output_port(), mass->get_input_port());
  builder.ExportOutput(mass->get_output_port(), "state");
  return builder.Build("loop");
}

TEST(DiagramTest, ClosedLoopEqualsTheSameSystemAsOneLeaf) {
  const auto diagram = SpringMassLoop(3.0, 0.7);
  const test::ClosedLoopSpringMass leaf(2.0, 0.3, 5.0, 3.0, 0.7, 1.0, -0.5);
  auto dc = diagram->CreateDefaultContext();
  auto lc = leaf.CreateDefaultContext();
  ASSERT_EQ(diagram->num_continuous_states(), 2);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Vector2d x = Eigen::Vector2d::Random() * 3.0;
    dc->SetContinuousState(x);
    lc->SetContinuousState(x);
    Eigen::VectorXd d1(2), d2(2);
    diagram->CalcTimeDerivatives(*dc, d1);
    leaf.CalcTimeDerivatives(*lc, d2);
    EXPECT_EQ(d1, d2);  // the same arithmetic in the same order: bitwise equal
    EXPECT_EQ(diagram->get_output_port(0).Eval(*dc), x);
  }
}

TEST(DiagramTest, ContinuousStateIsContiguousAndSharedWithSubcontexts) {
  DiagramBuilder builder;
  auto* a = builder.AddSystem<test::IntegratorBlock>(2, 1.0, "a");
  auto* b = builder.AddSystem<test::IntegratorBlock>(3, 2.0, "b");
  builder.ExportInput(a->get_input_port(), "ua");
  builder.ExportInput(b->get_input_port(), "ub");
  auto diagram = builder.Build();
  auto context = diagram->CreateDefaultContext();
  EXPECT_EQ(context->get_continuous_state().size(), 5);
  EXPECT_EQ(diagram->continuous_state_offset(1), 2);
  Context& bc = diagram->GetMutableSubsystemContext(*b, context.get());
  bc.get_mutable_continuous_state()[0] = 7.0;
  EXPECT_EQ(context->get_continuous_state()[2], 7.0);
  EXPECT_EQ(&diagram->GetSubsystemByName("a"), a);
}

TEST(DiagramTest, ExportedInputsReachSubsystemsAndNestedDiagramsWork) {
  DiagramBuilder inner_builder;
  auto* gain = inner_builder.AddSystem<Gain>(3.0, 2, "triple");
  inner_builder.ExportInput(gain->get_input_port(), "in");
  inner_builder.ExportOutput(gain->get_output_port(), "out");
  auto inner = inner_builder.Build("inner");
  EXPECT_TRUE(inner->get_output_port(0).direct_feedthrough());

  DiagramBuilder builder;
  auto* source = builder.AddSystem<ConstantVectorSource>(Eigen::Vector2d(1.0, -2.0), "src");
  auto* nested = builder.AddSystem(std::move(inner));
  builder.Connect(source->get_output_port(), nested->get_input_port(0));
  builder.ExportOutput(nested->get_output_port(0));
  auto outer = builder.Build("outer");
  auto context = outer->CreateDefaultContext();
  EXPECT_EQ(outer->get_output_port(0).Eval(*context), Eigen::Vector2d(3.0, -6.0));
  EXPECT_FALSE(outer->get_output_port(0).direct_feedthrough());
  // Changing the source's value in the context invalidates the cached output.
  source->SetValue(&outer->GetMutableSubsystemContext(*source, context.get()),
                   Eigen::Vector2d(0.5, 0.5));
  EXPECT_EQ(outer->get_output_port(0).Eval(*context), Eigen::Vector2d(1.5, 1.5));
}

// An input connected to a nested diagram's output reads the leaf output inside it (resolved
// once, when the context is created); a value fixed on the input still takes precedence.
TEST(DiagramTest, InputFedThroughANestedDiagramAndFixedOverride) {
  DiagramBuilder inner_builder;
  auto* triple = inner_builder.AddSystem<Gain>(3.0, 2, "triple");
  inner_builder.ExportInput(triple->get_input_port(), "in");
  inner_builder.ExportOutput(triple->get_output_port(), "out");
  DiagramBuilder builder;
  auto* source = builder.AddSystem<ConstantVectorSource>(Eigen::Vector2d(1.0, -2.0), "src");
  auto* nested = builder.AddSystem(inner_builder.Build("inner"));
  auto* half = builder.AddSystem<Gain>(0.5, 2, "half");
  builder.Connect(source->get_output_port(), nested->get_input_port(0));
  builder.Connect(nested->get_output_port(0), half->get_input_port());
  builder.ExportOutput(half->get_output_port());
  auto outer = builder.Build("outer");
  auto context = outer->CreateDefaultContext();
  EXPECT_EQ(outer->get_output_port(0).Eval(*context), Eigen::Vector2d(1.5, -3.0));
  const Context& triple_context = outer->GetSubsystemContext(*triple, *context);
  EXPECT_EQ(&triple_context.system(), triple);
  EXPECT_EQ(triple->get_input_port().Eval(triple_context), Eigen::Vector2d(1.0, -2.0));
  Context& half_context = outer->GetMutableSubsystemContext(*half, context.get());
  half->get_input_port().FixValue(&half_context, Eigen::Vector2d(4.0, 8.0));
  EXPECT_EQ(outer->get_output_port(0).Eval(*context), Eigen::Vector2d(2.0, 4.0));
}

TEST(DiagramTest, FixedDiagramInput) {
  DiagramBuilder builder;
  auto* sum = builder.AddSystem<Adder>(2, 1, "sum");
  builder.ExportInput(sum->get_input_port(0), "a");
  builder.ExportInput(sum->get_input_port(1), "b");
  builder.ExportOutput(sum->get_output_port());
  auto diagram = builder.Build();
  auto context = diagram->CreateDefaultContext();
  diagram->get_input_port(0).FixValue(context.get(), 1.5);
  EXPECT_THROW(diagram->get_output_port(0).Eval(*context), std::logic_error);
  diagram->get_input_port(1).FixValue(context.get(), 2.0);
  EXPECT_EQ(diagram->get_output_port(0).Eval(*context)[0], 3.5);
}

TEST(DiagramTest, ContextOfAnotherSystemIsRejected) {
  const auto diagram = SpringMassLoop(1.0, 1.0);
  const test::ClosedLoopSpringMass leaf(1, 0, 1, 1, 1, 0, 0);
  auto lc = leaf.CreateDefaultContext();
  Eigen::VectorXd d(2);
  EXPECT_THROW(diagram->CalcTimeDerivatives(*lc, d), std::logic_error);
}

}  // namespace
}  // namespace slung
