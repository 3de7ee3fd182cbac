#include "systems/primitives/gain.h"

#include <gtest/gtest.h>

namespace slung {
namespace {

TEST(GainTest, MatrixAndScalar) {
  Eigen::MatrixXd k(2, 3);
  k << 1, 2, 3, 4, 5, 6;
  Gain gain(k);
  auto c = gain.CreateDefaultContext();
  gain.get_input_port().FixValue(c.get(), Eigen::Vector3d(1, 0, -1));
  EXPECT_EQ(gain.get_output_port().Eval(*c), Eigen::Vector2d(-2, -2));
  EXPECT_TRUE(gain.get_output_port().direct_feedthrough());
  Gain scalar(-2.0, 2);
  auto s = scalar.CreateDefaultContext();
  scalar.get_input_port().FixValue(s.get(), Eigen::Vector2d(1.5, -1));
  EXPECT_EQ(scalar.get_output_port().Eval(*s), Eigen::Vector2d(-3, 2));
}

}  // namespace
}  // namespace slung
