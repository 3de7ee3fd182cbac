// The empirical region-of-attraction search on a system whose region of attraction is known:
// ẋ_i = −x_i + x_i² (i = 1, 2) converges to 0 iff x_1 < 1 and x_2 < 1, so the largest sublevel
// set xᵀPx ≤ c inside it with P = diag(p1, p2) has c = min(p1, p2).
#include "stability/region_of_attraction.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace slung {
namespace {

// RK4 to t = 40 s: converged when |x| < 1e-6, diverged when |x| > 1e3.
bool QuadraticSystemConverges(const Eigen::VectorXd& x0) {
  auto f = [](const Eigen::Vector2d& x) -> Eigen::Vector2d { return -x + x.cwiseProduct(x); };
  Eigen::Vector2d x = x0;
  const double h = 0.01;
  for (int k = 0; k < 4000; ++k) {
    const Eigen::Vector2d k1 = f(x), k2 = f(x + 0.5 * h * k1), k3 = f(x + 0.5 * h * k2),
                          k4 = f(x + h * k3);
    x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    if (x.norm() > 1e3) return false;
  }
  return x.norm() < 1e-6;
}

TEST(RegionOfAttractionTest, RecoversTheKnownLevelAndAxisOffsets) {
  RegionOfAttractionOptions o;
  o.directions = 256;
  o.validation = 400;
  o.relative_tolerance = 1e-3;
  o.jobs = 2;
  for (const auto& [p1, p2] : {std::pair{1.0, 1.0}, std::pair{0.25, 1.0}, std::pair{4.0, 2.0}}) {
    const Eigen::Matrix2d p = Eigen::Vector2d(p1, p2).asDiagonal();
    const RegionOfAttractionEstimate r =
        EstimateRegionOfAttraction(p, QuadraticSystemConverges, o, {0, 1});
    const double exact = std::min(p1, p2);
    // Sampling can only miss the touching point, never call a converging state divergent: the
    // estimate is at or slightly above the exact level (directions every ~2π/256 rad).
    EXPECT_GE(r.level, exact * (1.0 - 2e-3)) << p1 << ", " << p2;
    EXPECT_LE(r.level, exact * 1.02) << p1 << ", " << p2;
    EXPECT_LE(r.failed_level / r.level, 1.0 + 1e-3 + 1e-12);
    ASSERT_EQ(r.failed_state.size(), 2);
    EXPECT_GE(r.failed_state.maxCoeff(), 1.0);  // outside the true region
    if (r.validation_failures > 0) {
      EXPECT_GE(r.first_validation_failure.maxCoeff(), 1.0);
    }
    EXPECT_EQ(r.validation_trials, 400);
    // Along each axis the system recovers from every offset below 1 and from none above.
    ASSERT_EQ(r.axis_recovery.size(), 2u);
    EXPECT_EQ(r.axis_unbounded, std::vector<char>(2, 0));
    for (double s : r.axis_recovery) {
      EXPECT_LE(s, 1.0);
      EXPECT_GE(s, 1.0 / (1.0 + 2e-3));
    }
    EXPECT_NEAR(r.axis_extent(0), std::sqrt(r.level / p1), 1e-12);
  }
}

TEST(RegionOfAttractionTest, SameResultWhateverTheThreadCount) {
  RegionOfAttractionOptions o;
  o.directions = 32;
  o.validation = 50;
  const Eigen::Matrix2d p = Eigen::Vector2d(1.0, 3.0).asDiagonal();
  const RegionOfAttractionEstimate a = EstimateRegionOfAttraction(p, QuadraticSystemConverges, o);
  o.jobs = 3;
  const RegionOfAttractionEstimate b = EstimateRegionOfAttraction(p, QuadraticSystemConverges, o);
  EXPECT_EQ(a.level, b.level);
  EXPECT_EQ(a.validation_failures, b.validation_failures);
}

TEST(RegionOfAttractionTest, BadInputIsRefused) {
  const auto yes = [](const Eigen::VectorXd&) { return true; };
  Eigen::Matrix2d asymmetric;
  asymmetric << 1, 0.5, 0, 1;
  EXPECT_THROW(EstimateRegionOfAttraction(asymmetric, yes, {}), std::invalid_argument);
  EXPECT_THROW(EstimateRegionOfAttraction(-Eigen::Matrix2d::Identity(), yes, {}),
               std::invalid_argument);
  RegionOfAttractionOptions o;
  o.initial_level = 0.0;
  EXPECT_THROW(EstimateRegionOfAttraction(Eigen::Matrix2d::Identity(), yes, o),
               std::invalid_argument);
  EXPECT_THROW(EstimateRegionOfAttraction(Eigen::Matrix2d::Identity(), yes, {}, {2}),
               std::invalid_argument);
  // Everything converges: the level is the cap, with no failure.
  o = {};
  o.max_level = 64.0;
  o.validation = 10;
  const RegionOfAttractionEstimate all =
      EstimateRegionOfAttraction(Eigen::Matrix2d::Identity(), yes, o);
  EXPECT_EQ(all.level, 64.0);
  EXPECT_TRUE(std::isinf(all.failed_level));
}

}  // namespace
}  // namespace slung
