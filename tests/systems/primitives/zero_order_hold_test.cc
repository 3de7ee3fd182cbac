#include "systems/primitives/zero_order_hold.h"

#include <gtest/gtest.h>

#include "systems/simulation/simulator.h"

namespace slung {
namespace {

TEST(ZeroOrderHoldTest, HoldsBetweenSamplesAndIsNotFeedthrough) {
  ZeroOrderHold zoh(0.5, Eigen::VectorXd::Constant(1, -1.0));
  EXPECT_FALSE(zoh.get_output_port().direct_feedthrough());
  Simulator sim(zoh);
  zoh.get_input_port().FixValue(&sim.get_mutable_context(), 3.0);
  EXPECT_EQ(zoh.get_output_port().Eval(sim.get_context())[0], -1.0);  // before the first sample
  sim.Initialize();                                                   // samples at t = 0
  EXPECT_EQ(zoh.get_output_port().Eval(sim.get_context())[0], 3.0);
  zoh.get_input_port().FixValue(&sim.get_mutable_context(), 4.0);
  sim.AdvanceTo(0.49);
  EXPECT_EQ(zoh.get_output_port().Eval(sim.get_context())[0], 3.0);
  sim.AdvanceTo(0.5);
  EXPECT_EQ(zoh.get_output_port().Eval(sim.get_context())[0], 4.0);
}

}  // namespace
}  // namespace slung
