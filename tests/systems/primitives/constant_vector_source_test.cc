#include "systems/primitives/constant_vector_source.h"

#include <gtest/gtest.h>

namespace slung {
namespace {

TEST(ConstantVectorSourceTest, OutputsItsValuePerContext) {
  ConstantVectorSource source(Eigen::Vector3d(1, 2, 3));
  auto a = source.CreateDefaultContext();
  auto b = source.CreateDefaultContext();
  source.SetValue(b.get(), Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(source.get_output_port().Eval(*a), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(source.get_output_port().Eval(*b), Eigen::Vector3d(0, 0, 1));
  EXPECT_FALSE(source.get_output_port().direct_feedthrough());
  EXPECT_THROW(source.SetValue(a.get(), Eigen::Vector2d(0, 0)), std::invalid_argument);
}

}  // namespace
}  // namespace slung
