#include "systems/math/counter_random.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace slung {
namespace {

// Moments of N standard normal samples: mean ~ N(0, 1/N), mean square ~ N(1, 2/N), fourth
// moment ~ N(3, 96/N); tolerances of 5 standard errors.
TEST(CounterRandomTest, NormalSamplesHaveStandardMomentsOnEveryChannel) {
  const int n = 100000;
  for (int channel : {0, 2, 100, 115}) {
    double m1 = 0, m2 = 0, m4 = 0;
    for (int k = 0; k < n; ++k) {
      const double x = CounterNormal(3, channel, k);
      m1 += x;
      m2 += x * x;
      m4 += x * x * x * x;
    }
    EXPECT_NEAR(m1 / n, 0.0, 5.0 * std::sqrt(1.0 / n)) << channel;
    EXPECT_NEAR(m2 / n, 1.0, 5.0 * std::sqrt(2.0 / n)) << channel;
    EXPECT_NEAR(m4 / n, 3.0, 5.0 * std::sqrt(96.0 / n)) << channel;
  }
}

// Neighbouring channels and neighbouring samples must be uncorrelated: the sample correlation of
// N independent pairs has standard error 1/√N.
TEST(CounterRandomTest, ChannelsAndLagsAreUncorrelated) {
  const int n = 100000;
  double cross = 0, lag = 0;
  for (int k = 0; k < n; ++k) {
    cross += CounterNormal(5, 100, k) * CounterNormal(5, 101, k);
    lag += CounterNormal(5, 100, k) * CounterNormal(5, 100, k + 1);
  }
  EXPECT_NEAR(cross / n, 0.0, 5.0 / std::sqrt(n));
  EXPECT_NEAR(lag / n, 0.0, 5.0 / std::sqrt(n));
}

TEST(CounterRandomTest, DependsOnlyOnSeedChannelAndIndex) {
  EXPECT_EQ(CounterNormal(9, 104, 77), CounterNormal(9, 104, 77));
  std::set<double> values;
  for (uint64_t seed : {1u, 2u})
    for (int channel : {0, 1, 100})
      for (uint64_t k : {0u, 1u, 1000u}) values.insert(CounterNormal(seed, channel, k));
  EXPECT_EQ(values.size(), 18u);
  for (int k = 0; k < 10000; ++k) {
    const double u = CounterUniform(11, 3, k);
    ASSERT_GT(u, 0.0);
    ASSERT_LT(u, 1.0);
  }
}

}  // namespace
}  // namespace slung
