#include "systems/framework/context.h"

#include <gtest/gtest.h>

#include "systems/framework/leaf_system.h"

namespace slung {
namespace {

// Counts how often its output is computed, to observe the cache.
class Counting final : public LeafSystem {
 public:
  Counting() : LeafSystem("counting") {
    DeclareContinuousState(Eigen::Vector2d(1.0, 2.0));
    DeclareDiscreteState(Eigen::VectorXd::Constant(1, 5.0));
    DeclareNumericParameters(Eigen::VectorXd::Constant(1, 10.0));
    DeclareVectorInputPort("u", 1);
    DeclareVectorOutputPort("y", 1, &Counting::Calc, DirectFeedthrough::kYes);
  }
  mutable int calls = 0;

 private:
  void Calc(const Context& c, Eigen::VectorXd* y) const {
    ++calls;
    (*y)[0] = c.get_continuous_state().sum() + c.get_discrete_state()[0] +
              c.get_numeric_parameters()[0] + get_input_port(0).Eval(c)[0] + c.get_time();
  }
};

TEST(ContextTest, DefaultsAndCachedOutputs) {
  Counting sys;
  auto c = sys.CreateDefaultContext();
  EXPECT_EQ(c->get_continuous_state(), Eigen::Vector2d(1.0, 2.0));
  EXPECT_EQ(c->get_discrete_state()[0], 5.0);
  EXPECT_EQ(c->get_numeric_parameters()[0], 10.0);
  EXPECT_THROW(sys.get_output_port(0).Eval(*c), std::logic_error);  // input not fixed
  sys.calls = 0;
  sys.get_input_port(0).FixValue(c.get(), 1.0);
  EXPECT_EQ(sys.get_output_port(0).Eval(*c)[0], 19.0);
  EXPECT_EQ(sys.get_output_port(0).Eval(*c)[0], 19.0);
  EXPECT_EQ(sys.calls, 1);
  c->SetTime(2.0);
  EXPECT_EQ(sys.get_output_port(0).Eval(*c)[0], 21.0);
  c->get_mutable_discrete_state()[0] = 0.0;
  EXPECT_EQ(sys.get_output_port(0).Eval(*c)[0], 16.0);
  c->get_mutable_numeric_parameters()[0] = 0.0;
  EXPECT_EQ(sys.get_output_port(0).Eval(*c)[0], 6.0);
  c->get_mutable_continuous_state()[0] = 0.0;
  EXPECT_EQ(sys.get_output_port(0).Eval(*c)[0], 5.0);
  EXPECT_EQ(sys.calls, 5);
}

TEST(ContextTest, SetFromCopiesEverything) {
  Counting sys;
  auto a = sys.CreateDefaultContext();
  auto b = sys.CreateDefaultContext();
  a->SetTime(3.0);
  a->SetContinuousState(Eigen::Vector2d(-1.0, -2.0));
  a->get_mutable_discrete_state()[0] = 8.0;
  a->get_mutable_numeric_parameters()[0] = 0.25;  // differs from b's default 10
  sys.get_input_port(0).FixValue(a.get(), 4.0);
  sys.get_input_port(0).FixValue(b.get(), 100.0);
  EXPECT_EQ(sys.get_output_port(0).Eval(*b)[0], 1.0 + 2.0 + 5.0 + 10.0 + 100.0);  // cached
  b->SetFrom(*a);
  EXPECT_EQ(b->get_time(), 3.0);
  EXPECT_EQ(b->get_continuous_state(), Eigen::Vector2d(-1.0, -2.0));
  EXPECT_EQ(b->get_discrete_state()[0], 8.0);
  EXPECT_EQ(b->get_numeric_parameters()[0], 0.25);
  // Every field, the fixed input included, and no stale cache: -1 - 2 + 8 + 0.25 + 4 + 3.
  EXPECT_EQ(sys.get_output_port(0).Eval(*b)[0], 12.25);
  EXPECT_EQ(sys.get_output_port(0).Eval(*a)[0], 12.25);
}

TEST(ContextTest, WrongSizesAreRejected) {
  Counting sys;
  auto c = sys.CreateDefaultContext();
  EXPECT_THROW(c->SetContinuousState(Eigen::Vector3d::Zero()), std::invalid_argument);
  EXPECT_THROW(sys.get_input_port(0).FixValue(c.get(), Eigen::Vector2d::Zero()),
               std::invalid_argument);
  EXPECT_THROW(sys.GetInputPort("nope"), std::out_of_range);
}

}  // namespace
}  // namespace slung
