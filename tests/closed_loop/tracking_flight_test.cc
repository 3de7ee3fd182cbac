#include "closed_loop/tracking_flight.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "config/paper_cases.h"

namespace slung {
namespace {

Scenario Short(ControllerType controller) {
  Scenario s = MakePaperScenario(PaperCases()[0], controller);  // p2p, 0.5 kg
  s.duration = 2.0;
  return s;
}

TEST(TrackingFlightTest, SamplesAtTheLogInstants) {
  const TrackingFlight f = RunTrackingFlight(Short(ControllerType::kVarParam));
  const TimeSeries& log = f.result.log;
  ASSERT_GT(log.size(), 10);
  ASSERT_EQ(f.tracking.size(), log.size());
  EXPECT_EQ(f.tracking.ColumnIndex("attitude_error"), 0);
  EXPECT_DOUBLE_EQ(f.result.simulated_time, 2.0);
  EXPECT_GT(f.result.statistics.steps, 0);
  double max_error = 0.0;
  for (int k = 0; k < log.size(); ++k) {
    EXPECT_DOUBLE_EQ(f.tracking.time(k), log.time(k)) << k;
    // Without a shaper the controller follows p_d itself.
    for (const std::string axis : {"x", "y", "z"}) {
      EXPECT_NEAR(f.tracking.value(k, f.tracking.ColumnIndex(axis + "_c")),
                  log.value(k, log.ColumnIndex(axis + "_d")), 1e-12)
          << axis << " " << k;
    }
    const double e = f.tracking.value(k, 0);
    EXPECT_TRUE(std::isfinite(e) && e >= 0.0 && e <= M_PI) << k;
    max_error = std::max(max_error, e);
  }
  EXPECT_GT(max_error, 1e-3);  // the step to (1, 1, 1) m tilts the desired attitude away
}

TEST(TrackingFlightTest, TheSmcFollowsTheShapedReference) {
  const TrackingFlight f = RunTrackingFlight(Short(ControllerType::kSmc));
  const TimeSeries& log = f.result.log;
  const int k = log.size() / 4;  // during the shaper's delay
  EXPECT_GT(std::abs(f.tracking.value(k, f.tracking.ColumnIndex("x_c")) -
                     log.value(k, log.ColumnIndex("x_d"))),
            1e-3);
}

TEST(TrackingFlightTest, PayloadChangesAreRejected) {
  Scenario s = Short(ControllerType::kVarParam);
  s.payload_changes.push_back({1.0, 0.2});
  EXPECT_THROW(RunTrackingFlight(s), std::invalid_argument);
}

}  // namespace
}  // namespace slung
