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

TEST(VectorLogSinkTest, AReservedLogNeverMovesAndIsTakenWithoutACopy) {
  VectorLogSink sink(2, 0.25, {"a", "b"});
  Simulator sim(sink);
  sink.get_input_port().FixValue(&sim.get_mutable_context(), Eigen::Vector2d(1, 2));
  sink.ReserveLog(sim.get_context(), 10.0);
  sim.AdvanceTo(0.0);
  const double* storage = sink.FindLog(sim.get_context()).values().data();
  sim.AdvanceTo(10.0);
  ASSERT_EQ(sink.FindLog(sim.get_context()).size(), 41);
  // Every sample up to the reserved time went into the storage reserved at the start.
  EXPECT_EQ(sink.FindLog(sim.get_context()).values().data(), storage);
  const TimeSeries taken = sink.TakeLog(sim.get_context());
  EXPECT_EQ(taken.values().data(), storage);
  EXPECT_EQ(taken.size(), 41);
  EXPECT_EQ(taken.time(40), 10.0);
  const TimeSeries& left = sink.FindLog(sim.get_context());
  EXPECT_TRUE(left.empty());
  EXPECT_EQ(left.labels(), taken.labels());
  EXPECT_THROW(sink.ReserveLog(sim.get_context(), -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace slung
