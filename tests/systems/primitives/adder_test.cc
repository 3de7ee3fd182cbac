#include "systems/primitives/adder.h"

#include <gtest/gtest.h>

namespace slung {
namespace {

TEST(AdderTest, SumsAllInputs) {
  Adder adder(3, 2);
  auto c = adder.CreateDefaultContext();
  adder.get_input_port(0).FixValue(c.get(), Eigen::Vector2d(1, 2));
  adder.get_input_port(1).FixValue(c.get(), Eigen::Vector2d(10, 20));
  adder.get_input_port(2).FixValue(c.get(), Eigen::Vector2d(-1, -1));
  EXPECT_EQ(adder.GetOutputPort("sum").Eval(*c), Eigen::Vector2d(10, 21));
  EXPECT_EQ(adder.GetInputPort("u2").index(), 2);
  EXPECT_THROW(Adder(0, 1), std::invalid_argument);
}

}  // namespace
}  // namespace slung
