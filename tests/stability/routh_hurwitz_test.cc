#include "stability/routh_hurwitz.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "stability/closed_loop_matrix.h"
#include "tests/stability/design_test_util.h"
#include "tests/stability/reference_closed_loop.h"

namespace slung {
namespace {

using testing::MonicPolynomialFromRoots;
using testing::RandomGains;

constexpr double kG = 9.81;

QuarticCoefficients QuarticFromRoots(const Eigen::Vector4cd& roots) {
  const Eigen::VectorXd c = MonicPolynomialFromRoots(roots);
  return {c(1), c(2), c(3), c(4)};
}

TEST(RouthHurwitzTest, QuarticConditionsFollowTheRoots) {
  using C = std::complex<double>;
  // Stable: all roots in the open left half plane.
  EXPECT_TRUE(AllConditionsPass(
      QuarticHurwitzConditions(QuarticFromRoots({C(-1, 0), C(-2, 0), C(-3, 0), C(-4, 0)}), "q")));
  EXPECT_TRUE(AllConditionsPass(QuarticHurwitzConditions(
      QuarticFromRoots({C(-0.01, 3), C(-0.01, -3), C(-5, 1), C(-5, -1)}), "q")));
  // Unstable pair with all coefficients positive: only a determinant condition catches it.
  const auto unstable = QuarticHurwitzConditions(
      QuarticFromRoots({C(0.05, 3), C(0.05, -3), C(-5, 1), C(-5, -1)}), "q");
  EXPECT_FALSE(AllConditionsPass(unstable));
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(unstable[i].pass) << unstable[i].name;
  EXPECT_FALSE(unstable[5].pass);
  // Roots on the imaginary axis are not asymptotically stable: a determinant is exactly zero.
  const auto axis =
      QuarticHurwitzConditions(QuarticFromRoots({C(0, 2), C(0, -2), C(-1, 0), C(-3, 0)}), "q");
  EXPECT_FALSE(AllConditionsPass(axis));
  EXPECT_NEAR(axis[5].value, 0.0, 1e-9);
  // ... also when rounding leaves it slightly positive.
  QuarticCoefficients c = QuarticFromRoots({C(0, 2), C(0, -2), C(-1, 0), C(-3, 0)});
  const auto exact = QuarticHurwitzConditions(c, "q");
  const double target = 0.3 * kConditionTolerance * exact[5].scale;
  c.a0 += (exact[5].value - target) / (c.a3 * c.a3);  // moves Δ3 to ≈ target > 0
  const auto nudged = QuarticHurwitzConditions(c, "q");
  EXPECT_GT(nudged[5].value, 0.0);
  EXPECT_FALSE(nudged[5].pass);
}

TEST(RouthHurwitzTest, CubicAndQuadraticConditionsFollowTheRoots) {
  using C = std::complex<double>;
  auto cubic = [](const Eigen::Vector3cd& r) {
    const Eigen::VectorXd c = MonicPolynomialFromRoots(r);
    return CubicCoefficients{c(1), c(2), c(3)};
  };
  EXPECT_TRUE(
      AllConditionsPass(CubicHurwitzConditions(cubic({C(-1, 2), C(-1, -2), C(-0.1, 0)}), "c")));
  EXPECT_FALSE(
      AllConditionsPass(CubicHurwitzConditions(cubic({C(0.1, 2), C(0.1, -2), C(-3, 0)}), "c")));
  EXPECT_FALSE(
      AllConditionsPass(CubicHurwitzConditions(cubic({C(-1, 2), C(-1, -2), C(0.2, 0)}), "c")));
  EXPECT_TRUE(AllConditionsPass(QuadraticHurwitzConditions({3.0, 2.0}, "z")));
  EXPECT_FALSE(AllConditionsPass(QuadraticHurwitzConditions({-3.0, 2.0}, "z")));
  EXPECT_FALSE(AllConditionsPass(QuadraticHurwitzConditions({3.0, -2.0}, "z")));
  EXPECT_FALSE(AllConditionsPass({}));
}

// The 14 conditions are necessary and sufficient: they must agree with the eigenvalues of A2
// on random gains, stable and unstable.
TEST(RouthHurwitzTest, AgreesWithEigenvaluesOfA2OnRandomGains) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> length(0.2, 3.0);
  int stable = 0, unstable = 0, coupled_unstable = 0;
  for (int trial = 0; trial < 5000; ++trial) {
    // Mostly positive gains (where the interesting, determinant-only failures are), some
    // negative ones.
    const PositionGains k = RandomGains(&rng, trial % 4 == 0 ? -3.0 : -0.3, 8.0);
    const double l = length(rng);
    const auto conditions = RouthHurwitzConditions(k, l, kG);
    ASSERT_EQ(conditions.size(), 14u);
    const double abscissa = SpectralAbscissa(ClosedLoopMatrix(k, l, kG));
    if (std::abs(abscissa) < 1e-7) continue;  // numerically on the boundary
    const bool hurwitz = abscissa < 0.0;
    EXPECT_EQ(AllConditionsPass(conditions), hurwitz)
        << "trial " << trial << " abscissa " << abscissa;
    (hurwitz ? stable : unstable)++;
    // Unstable although every gain is positive: the swing coupling alone destabilises.
    if (!hurwitz && (k.kpq.array() > 0).all() && (k.kdq.array() > 0).all() &&
        (k.kpl.array() > 0).all() && (k.kdl.array() > 0).all()) {
      ++coupled_unstable;
    }
  }
  EXPECT_GT(stable, 500);
  EXPECT_GT(unstable, 500);
  EXPECT_GT(coupled_unstable, 50);
}

// The closed forms in gains quoted in docs/stability.md, typed independently.
TEST(RouthHurwitzTest, ClosedFormsInGains) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 1000; ++trial) {
    const PositionGains k = RandomGains(&rng, -2.0, 8.0);
    const double l = 0.5 + 0.01 * (trial % 200);
    const double w = kG / l;
    const auto c = RouthHurwitzConditions(k, l, kG);
    const double kp = k.kpq(0), kd = k.kdq(0), kpl = k.kpl(1), kdl = k.kdl(1);
    const double expected[6] = {
        kd + kdl,
        kp + kpl + w,
        w * kd,
        w * kp,
        (kd + kdl) * (kp + kpl) + w * kdl,
        w * ((kd + kdl) * (kd * kpl - kdl * kp) + w * kd * kdl),
    };
    for (int i = 0; i < 6; ++i) {
      EXPECT_NEAR(c[i].value, expected[i], 1e-9 * (1.0 + std::abs(expected[i]))) << c[i].name;
    }
    EXPECT_EQ(c[0].name, "x-beta: a3");
    EXPECT_EQ(c[6].name, "y-alpha: a3");
    EXPECT_NEAR(c[10].value, (k.kdq(1) + k.kdl(0)) * (k.kpq(1) + k.kpl(0)) + w * k.kdl(0), 1e-8);
    EXPECT_EQ(c[12].value, k.kdq(2));
    EXPECT_EQ(c[13].value, k.kpq(2));
  }
}

TEST(RouthHurwitzTest, NamesAreUniqueAndExpressionsUseGainNames) {
  const auto c = RouthHurwitzConditions(testing::Table2Gains(1.0), 1.0, kG);
  std::set<std::string> names;
  for (const auto& x : c) names.insert(x.name);
  EXPECT_EQ(names.size(), c.size());
  EXPECT_NE(c[5].expression.find("kdL_beta"), std::string::npos);
  EXPECT_NE(c[11].expression.find("kpq_y"), std::string::npos);
}

}  // namespace
}  // namespace slung
