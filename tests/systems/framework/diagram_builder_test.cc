#include "systems/framework/diagram_builder.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "systems/primitives/adder.h"
#include "systems/primitives/constant_vector_source.h"
#include "systems/primitives/gain.h"
#include "systems/primitives/zero_order_hold.h"
#include "tests/common/test_systems.h"

namespace slung {
namespace {

using ::testing::HasSubstr;

std::string BuildError(DiagramBuilder& builder) {
  try {
    builder.Build();
  } catch (const std::logic_error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(DiagramBuilderTest, SizeMismatchNamesBothPorts) {
  DiagramBuilder builder;
  auto* source = builder.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Zero(22), "plant");
  auto* gain = builder.AddSystem<Gain>(1.0, 20, "ctrl");
  builder.Connect(source->get_output_port(), gain->get_input_port());
  EXPECT_EQ(BuildError(builder),
            "Connect: size mismatch: output 'y' of 'plant' (22) -> input 'u' of 'ctrl' (20)");
}

TEST(DiagramBuilderTest, InputConnectedTwice) {
  DiagramBuilder builder;
  auto* a = builder.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Zero(2), "a");
  auto* b = builder.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Zero(2), "b");
  auto* gain = builder.AddSystem<Gain>(1.0, 2, "g");
  builder.Connect(a->get_output_port(), gain->get_input_port());
  builder.Connect(b->get_output_port(), gain->get_input_port());
  EXPECT_THAT(BuildError(builder), HasSubstr("input 'u' of 'g' is connected twice"));
}

TEST(DiagramBuilderTest, ExportedAndConnectedInput) {
  DiagramBuilder builder;
  auto* a = builder.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Zero(2), "a");
  auto* gain = builder.AddSystem<Gain>(1.0, 2, "g");
  builder.Connect(a->get_output_port(), gain->get_input_port());
  builder.ExportInput(gain->get_input_port());
  EXPECT_THAT(BuildError(builder), HasSubstr("input 'u' of 'g' is already connected or exported"));
}

TEST(DiagramBuilderTest, UnconnectedInput) {
  DiagramBuilder builder;
  builder.AddSystem<Adder>(2, 3, "sum");
  const std::string error = BuildError(builder);
  EXPECT_THAT(error, HasSubstr("input 'u0' of 'sum' is neither connected nor exported"));
  EXPECT_THAT(error, HasSubstr("input 'u1' of 'sum' is neither connected nor exported"));
}

TEST(DiagramBuilderTest, SystemAddedTwice) {
  DiagramBuilder builder;
  auto* gain = builder.AddSystem<Gain>(1.0, 1, "g");
  builder.ExportInput(gain->get_input_port());
  builder.AddSystem(std::unique_ptr<Gain>(gain));  // the same object again
  EXPECT_THAT(BuildError(builder), HasSubstr("system 'g' was added twice"));
}

TEST(DiagramBuilderTest, SystemFromAnotherBuilder) {
  DiagramBuilder other;
  auto* foreign = other.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Zero(1), "foreign");
  DiagramBuilder builder;
  auto* gain = builder.AddSystem<Gain>(1.0, 1, "g");
  builder.Connect(foreign->get_output_port(), gain->get_input_port());
  EXPECT_THAT(BuildError(builder),
              HasSubstr("Connect: system 'foreign' was not added to this builder"));
  // Adding a system that another builder owns is refused as well.
  DiagramBuilder third;
  third.AddSystem(std::unique_ptr<ConstantVectorSource>(foreign));
  EXPECT_THAT(BuildError(third), HasSubstr("'foreign' already belongs to another builder"));
}

TEST(DiagramBuilderTest, DuplicateNames) {
  DiagramBuilder builder;
  builder.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Zero(1), "twin");
  builder.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Zero(1), "twin");
  EXPECT_THAT(BuildError(builder), HasSubstr("two systems are named 'twin'"));
}

TEST(DiagramBuilderTest, DuplicateExportedNames) {
  DiagramBuilder builder;
  auto* a = builder.AddSystem<Gain>(1.0, 1, "a");
  auto* b = builder.AddSystem<Gain>(1.0, 1, "b");
  builder.ExportInput(a->get_input_port(), "u");
  builder.ExportInput(b->get_input_port(), "u");
  builder.ExportOutput(a->get_output_port(), "y");
  builder.ExportOutput(b->get_output_port(), "y");
  const std::string error = BuildError(builder);
  EXPECT_THAT(error, HasSubstr("two diagram inputs are named 'u'"));
  EXPECT_THAT(error, HasSubstr("two diagram outputs are named 'y'"));
}

TEST(DiagramBuilderTest, AlgebraicLoopListsTheCycle) {
  DiagramBuilder builder;
  auto* source = builder.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Zero(1), "src");
  auto* sum = builder.AddSystem<Adder>(2, 1, "sum");
  auto* gain = builder.AddSystem<Gain>(0.5, 1, "g");
  builder.Connect(source->get_output_port(), sum->get_input_port(0));
  builder.Connect(sum->get_output_port(), gain->get_input_port());
  builder.Connect(gain->get_output_port(), sum->get_input_port(1));
  const std::string error = BuildError(builder);
  EXPECT_THAT(error, HasSubstr("algebraic loop"));
  EXPECT_THAT(error, HasSubstr("output 'sum' of 'sum' -> input 'u' of 'g' -> output 'y' of 'g' "
                               "-> input 'u1' of 'sum' -> output 'sum' of 'sum'"));
}

TEST(DiagramBuilderTest, LoopThroughStateIsNotAlgebraic) {
  DiagramBuilder builder;
  auto* mass = builder.AddSystem<test::SpringMass>(1.0, 0.0, 1.0, 1.0, 0.0);
  Eigen::MatrixXd k(1, 2);
  k << -1.0, -0.1;
  auto* gain = builder.AddSystem<Gain>(k, "feedback");
  builder.Connect(mass->get_output_port(), gain->get_input_port());
  builder.Connect(gain->get_output_port(), mass->get_input_port());
  EXPECT_NO_THROW(builder.Build());
}

TEST(DiagramBuilderTest, LoopThroughZeroOrderHoldIsNotAlgebraic) {
  DiagramBuilder builder;
  auto* sum = builder.AddSystem<Adder>(1, 1, "sum");
  auto* zoh = builder.AddSystem<ZeroOrderHold>(0.1, 1);
  builder.Connect(sum->get_output_port(), zoh->get_input_port());
  builder.Connect(zoh->get_output_port(), sum->get_input_port(0));
  EXPECT_NO_THROW(builder.Build());
}

TEST(DiagramBuilderTest, SingleUse) {
  DiagramBuilder builder;
  builder.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Zero(1), "a");
  builder.Build();
  EXPECT_THROW(builder.Build(), std::logic_error);
  EXPECT_THROW(builder.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Zero(1), "b"),
               std::logic_error);
}

TEST(DiagramBuilderTest, RenamingAfterAddingIsRefused) {
  DiagramBuilder builder;
  auto* a = builder.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Zero(1), "a");
  EXPECT_THROW(a->set_name("b"), std::logic_error);
}

}  // namespace
}  // namespace slung
