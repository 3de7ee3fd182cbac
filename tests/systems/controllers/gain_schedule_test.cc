#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "systems/controllers/knot_gain_schedule.h"
#include "systems/controllers/paper_gain_schedule.h"
#include "tests/common/table2.h"

namespace slung {
namespace {

using Interp = KnotGainSchedule::Interpolation;
using ::testing::HasSubstr;

using test::Table2;

TEST(PaperGainScheduleTest, MatchesTable2) {
  PaperGainSchedule s;
  for (double m : {0.0, 0.25, 0.5, 1.0, 1.7}) {
    EXPECT_LT((ToVector(s.Evaluate(m)) - Table2(m)).norm(), 1e-15) << m;
  }
  EXPECT_EQ(s.Clone()->description(), "paper Table 2");
}

TEST(PositionGainsTest, VectorRoundTrip) {
  PositionGainVector v;
  for (int i = 0; i < kNumPositionGains; ++i) v(i) = i + 0.5;
  EXPECT_EQ(ToVector(GainsFromVector(v)), v);
  EXPECT_EQ(GainsFromVector(v).km, 10.5);
  EXPECT_EQ(GainsFromVector(v).kdl(1), 9.5);
}

TEST(KnotGainScheduleTest, LinearReproducesAffinePaperScheduleAtAndBetweenKnots) {
  const std::vector<double> masses = {0.0, 0.3, 0.5, 1.0, 2.0};
  for (Interp interp : {Interp::kPiecewiseLinear, Interp::kMonotoneCubic}) {
    const auto s = KnotGainSchedule::Sample(PaperGainSchedule(), masses, interp);
    for (double m = 0.0; m <= 2.0; m += 0.0137) {
      EXPECT_LT((ToVector(s.Evaluate(m)) - Table2(m)).norm(), 1e-13) << m;
    }
    for (double m : masses) EXPECT_LT((ToVector(s.Evaluate(m)) - Table2(m)).norm(), 1e-14);
    // Constant extrapolation outside the knots.
    EXPECT_EQ(ToVector(s.Evaluate(-1.0)), Table2(0.0));
    EXPECT_EQ(ToVector(s.Evaluate(5.0)), Table2(2.0));
    EXPECT_EQ(ToVector(s.Evaluate(std::nan(""))), Table2(0.0));
  }
}

TEST(KnotGainScheduleTest, LinearIsTheChordBetweenKnots) {
  std::vector<GainKnot> knots(3);
  knots[0].mass = 0.0;
  knots[1].mass = 1.0;
  knots[2].mass = 3.0;
  knots[0].gains.km = 1.0;
  knots[1].gains.km = 5.0;
  knots[2].gains.km = 2.0;
  knots[1].gains.kpq = Eigen::Vector3d(1, 2, 3);
  KnotGainSchedule s(knots, Interp::kPiecewiseLinear);
  EXPECT_DOUBLE_EQ(s.Evaluate(0.25).km, 2.0);
  EXPECT_DOUBLE_EQ(s.Evaluate(2.0).km, 3.5);
  EXPECT_DOUBLE_EQ(s.Evaluate(2.0).kpq(2), 1.5);
  EXPECT_THAT(s.description(), HasSubstr("piecewise linear"));
}

// Random data with monotone and non-monotone stretches: the cubic passes through the knots, is
// continuous with a continuous derivative, and on each interval stays within the interval's end
// values and is monotone where the data are.
TEST(KnotGainScheduleTest, MonotoneCubicPreservesShape) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> step(0.05, 1.0);
  std::uniform_real_distribution<double> value(0.0, 10.0);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<GainKnot> knots(2 + trial % 6);
    double m = 0.0;
    for (size_t i = 0; i < knots.size(); ++i) {
      knots[i].mass = m;
      m += step(rng);
      PositionGainVector v;
      for (int c = 0; c < kNumPositionGains; ++c) v(c) = value(rng);
      // Component 0 increasing, 1 decreasing, the rest random.
      v(0) = 3.0 * i + 0.1 * value(rng);
      v(1) = -3.0 * i - 0.1 * value(rng) + 100.0;
      knots[i].gains = GainsFromVector(v);
    }
    KnotGainSchedule s(knots, Interp::kMonotoneCubic);
    for (const GainKnot& k : knots) {
      EXPECT_LT((ToVector(s.Evaluate(k.mass)) - ToVector(k.gains)).norm(), 1e-12);
    }
    for (size_t i = 0; i + 1 < knots.size(); ++i) {
      const PositionGainVector a = ToVector(knots[i].gains);
      const PositionGainVector b = ToVector(knots[i + 1].gains);
      const double h = knots[i + 1].mass - knots[i].mass;
      PositionGainVector prev = a;
      for (int j = 1; j <= 200; ++j) {
        const PositionGainVector cur = ToVector(s.Evaluate(knots[i].mass + h * j / 200.0));
        for (int c = 0; c < kNumPositionGains; ++c) {
          const double lo = std::min(a(c), b(c)) - 1e-12;
          const double hi = std::max(a(c), b(c)) + 1e-12;
          EXPECT_GE(cur(c), lo);
          EXPECT_LE(cur(c), hi);
          // Monotone in the direction of the interval's data.
          if (b(c) > a(c)) {
            EXPECT_GE(cur(c), prev(c) - 1e-12);
          }
          if (b(c) < a(c)) {
            EXPECT_LE(cur(c), prev(c) + 1e-12);
          }
        }
        prev = cur;
      }
    }
    // C¹ at interior knots: one-sided difference quotients agree.
    for (size_t i = 1; i + 1 < knots.size(); ++i) {
      const double e = 1e-6;
      const double x = knots[i].mass;
      const PositionGainVector left = (ToVector(s.Evaluate(x)) - ToVector(s.Evaluate(x - e))) / e;
      const PositionGainVector right = (ToVector(s.Evaluate(x + e)) - ToVector(s.Evaluate(x))) / e;
      EXPECT_LT((left - right).lpNorm<Eigen::Infinity>(), 1e-3 * (1.0 + left.norm()));
    }
    // Increasing/decreasing data give increasing/decreasing interpolants overall.
    double last0 = -1e300;
    double last1 = 1e300;
    for (double x = knots.front().mass; x <= knots.back().mass; x += 1e-3) {
      const PositionGains g = s.Evaluate(x);
      EXPECT_GE(g.kpq(0), last0 - 1e-12);
      EXPECT_LE(g.kpq(1), last1 + 1e-12);
      last0 = g.kpq(0);
      last1 = g.kpq(1);
    }
  }
}

TEST(KnotGainScheduleTest, MonotoneCubicIsSmootherThanLinearButThroughSameKnots) {
  // A convex data set: the cubic lies strictly between the knots' values but not on the chord.
  std::vector<GainKnot> knots(4);
  const double ms[] = {0.0, 1.0, 2.0, 3.0};
  const double ys[] = {0.0, 1.0, 4.0, 9.0};
  for (int i = 0; i < 4; ++i) {
    knots[i].mass = ms[i];
    knots[i].gains.km = ys[i];
  }
  KnotGainSchedule cubic(knots, Interp::kMonotoneCubic);
  KnotGainSchedule linear(knots, Interp::kPiecewiseLinear);
  EXPECT_NEAR(linear.Evaluate(1.5).km, 2.5, 1e-15);
  EXPECT_LT(cubic.Evaluate(1.5).km, 2.5);  // convex data: below the chord
  EXPECT_GT(cubic.Evaluate(1.5).km, 1.0);
}

TEST(KnotGainScheduleTest, RejectsBadKnots) {
  EXPECT_THROW(KnotGainSchedule({}, Interp::kPiecewiseLinear), std::invalid_argument);
  std::vector<GainKnot> knots(2);
  knots[0].mass = 1.0;
  knots[1].mass = 1.0;
  EXPECT_THROW(KnotGainSchedule(knots, Interp::kPiecewiseLinear), std::invalid_argument);
  knots[1].mass = 2.0;
  knots[1].gains.kdq(1) = std::nan("");
  EXPECT_THROW(KnotGainSchedule(knots, Interp::kMonotoneCubic), std::invalid_argument);
  // One knot is a constant schedule.
  KnotGainSchedule one({knots[0]}, Interp::kMonotoneCubic);
  EXPECT_EQ(ToVector(one.Evaluate(7.0)), ToVector(knots[0].gains));
}

}  // namespace
}  // namespace slung
