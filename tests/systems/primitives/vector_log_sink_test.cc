#include "systems/primitives/vector_log_sink.h"

#include <gtest/gtest.h>

#include "systems/simulation/simulator.h"

namespace slung {
namespace {

TEST(VectorLogSinkTest, RecordsPerContextAtItsPeriod) {
  VectorLogSink sink(2, 0.25, {"a", "b"});
  Simulator sim(sink);
  sink.get_input_port().FixValue(&sim.get_mutable_context(), Eigen::Vector2d(1, 2));
  sim.AdvanceTo(1.0);
  const TimeSeries& log = sink.GetLog(sim.get_context());
  ASSERT_EQ(log.size(), 5);
  EXPECT_EQ(log.time(4), 1.0);
  EXPECT_EQ(log.Column("b"), Eigen::VectorXd::Constant(5, 2.0));
  // Another context of the same sink has its own, empty log.
  auto other = sink.CreateDefaultContext();
  EXPECT_TRUE(sink.GetLog(*other).empty());
}

}  // namespace
}  // namespace slung
