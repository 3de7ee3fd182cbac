// The proof machinery of the continuum certificate: outward-rounded intervals, polynomials with
// interval coefficients, Bernstein range bounds with subdivision. Exact references use
// __float128 (113-bit significand: the sum and product of two doubles are exact there).
#include "stability/bernstein_bound.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "stability/interval.h"
#include "stability/interval_polynomial.h"

namespace slung {
namespace {

using Quad = __float128;

bool Encloses(const Interval& x, Quad exact) { return Quad(x.lo) <= exact && exact <= Quad(x.hi); }

TEST(IntervalTest, EnclosesExactSumsProductsAndQuotients) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-30, 30);
  int inexact = 0;
  for (int i = 0; i < 20000; ++i) {
    const double a = std::ldexp(mantissa(rng), exponent(rng));
    const double b = std::ldexp(mantissa(rng), exponent(rng) / 3);
    const Interval sum = Interval(a) + Interval(b);
    const Interval product = Interval(a) * Interval(b);
    EXPECT_TRUE(Encloses(sum, Quad(a) + Quad(b))) << a << " + " << b;
    EXPECT_TRUE(Encloses(product, Quad(a) * Quad(b))) << a << " * " << b;
    // Each end is within one ulp of the rounded result.
    EXPECT_LE(product.hi, std::nextafter(a * b, INFINITY));
    EXPECT_GE(product.lo, std::nextafter(a * b, -INFINITY));
    inexact += !product.IsPoint();
    if (b != 0.0) {
      const Interval q = Interval(a) / Interval(b);
      // lo·b ≤ a ≤ hi·b (for b > 0; reversed for b < 0), products exact in Quad.
      const Quad lo = Quad(q.lo) * Quad(b), hi = Quad(q.hi) * Quad(b);
      EXPECT_TRUE(b > 0 ? (lo <= Quad(a) && Quad(a) <= hi) : (hi <= Quad(a) && Quad(a) <= lo));
    }
  }
  EXPECT_GT(inexact, 10000);  // the test did exercise rounding
}

TEST(IntervalTest, ExactOperationsStayPoints) {
  EXPECT_TRUE((Interval(0.0) * Interval(0.1)).IsPoint());
  EXPECT_EQ((Interval(0.0) * Interval(0.1)).hi, 0.0);
  EXPECT_TRUE((Interval(2.0) * Interval(3.0)).IsPoint());
  EXPECT_TRUE((Interval(0.5) + Interval(0.25)).IsPoint());
  EXPECT_TRUE((Interval(1.0) / Interval(4.0)).IsPoint());
  const Interval third = Interval::Quotient(1.0, 3.0);
  EXPECT_FALSE(third.IsPoint());
  EXPECT_TRUE((third * Interval(3.0)).Contains(1.0));
  // Intervals multiply by sign cases.
  const Interval x = Interval(-2.0, 3.0) * Interval(-1.0, 4.0);
  EXPECT_EQ(x.lo, -8.0);
  EXPECT_EQ(x.hi, 12.0);
  EXPECT_THROW(Interval(1.0) / Interval(-1.0, 1.0), std::domain_error);
}

// (s − r)² + c: minimum c at s = r.
IntervalPolynomial ShiftedSquare(double r, double c) {
  const IntervalPolynomial x = IntervalPolynomial::Affine(Interval(-r), Interval(1.0));
  return x * x + IntervalPolynomial(Interval(c));
}

TEST(BernsteinBoundTest, BernsteinCoefficientsReproduceThePolynomial) {
  // p(s) = Σ b_i C(n,i) sⁱ(1−s)ⁿ⁻ⁱ rebuilt from the coefficients equals Horner.
  const IntervalPolynomial p(
      {Interval(0.3), Interval(-2.0), Interval(5.0), Interval(-1.5), Interval(0.7)});
  const std::vector<Interval> b = p.BernsteinCoefficients();
  ASSERT_EQ(b.size(), 5u);
  EXPECT_EQ(b.front().lo, 0.3);                                 // p(0)
  EXPECT_NEAR(b.back().Mid(), 0.3 - 2 + 5 - 1.5 + 0.7, 1e-15);  // p(1)
  const double binom[5] = {1, 4, 6, 4, 1};
  for (double s : {0.1, 0.37, 0.5, 0.91}) {
    double sum = 0.0;
    for (int i = 0; i <= 4; ++i) {
      sum += b[i].Mid() * binom[i] * std::pow(s, i) * std::pow(1 - s, 4 - i);
    }
    EXPECT_NEAR(sum, p.Evaluate(Interval(s)).Mid(), 1e-14) << s;
  }
}

TEST(BernsteinBoundTest, KnownMinima) {
  const PolynomialMinimum a = BoundMinimum(ShiftedSquare(0.3, 0.01));
  EXPECT_TRUE(a.minimum.Contains(0.01)) << a.minimum.ToString();
  EXPECT_LE(a.minimum.hi - a.minimum.lo, 1e-10);
  EXPECT_NEAR(a.argmin, 0.3, 1e-4);
  EXPECT_TRUE(a.Positive());
  // Minimum at an end: 2 − s on [0, 1] is 1 at s = 1.
  const PolynomialMinimum b =
      BoundMinimum(IntervalPolynomial::Affine(Interval(2.0), Interval(-1.0)));
  EXPECT_EQ(b.minimum.lo, 1.0);
  EXPECT_EQ(b.minimum.hi, 1.0);
  EXPECT_EQ(b.argmin, 1.0);
  // Chebyshev T4(2s − 1) = 8x⁴ − 8x² + 1: minimum −1 at x = ±1/√2.
  const IntervalPolynomial x = IntervalPolynomial::Affine(Interval(-1.0), Interval(2.0));
  const IntervalPolynomial x2 = x * x;
  const IntervalPolynomial t4 = IntervalPolynomial(Interval(8.0)) * x2 * x2 -
                                IntervalPolynomial(Interval(8.0)) * x2 +
                                IntervalPolynomial(Interval(1.0));
  const PolynomialMinimum c = BoundMinimum(t4);
  EXPECT_TRUE(c.minimum.Contains(-1.0)) << c.minimum.ToString();
  EXPECT_TRUE(c.Fails());
  const double x_at = 2.0 * c.argmin - 1.0;
  EXPECT_NEAR(std::abs(x_at), std::sqrt(0.5), 1e-4);
  // A double root: (s − 1/3)² has minimum 0, not proven positive, not proven failing unless
  // the enclosure reaches ≤ 0 at a point.
  const PolynomialMinimum d = BoundMinimum(ShiftedSquare(1.0 / 3.0, 0.0));
  EXPECT_FALSE(d.Positive());
  EXPECT_LE(d.minimum.lo, 0.0);
  EXPECT_GE(d.minimum.hi, 0.0);
  EXPECT_LE(d.minimum.hi, 1e-12);
}

// Random polynomials of degree 1–9: the enclosure brackets the minimum of dense sampling.
TEST(BernsteinBoundTest, EnclosureAgainstDenseSampling) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coefficient(-3.0, 3.0);
  for (int trial = 0; trial < 150; ++trial) {
    const int degree = 1 + trial % 9;
    std::vector<Interval> c;
    for (int k = 0; k <= degree; ++k) c.emplace_back(coefficient(rng));
    const IntervalPolynomial p(c);
    const PolynomialMinimum m = BoundMinimum(p);
    double sampled = INFINITY;
    constexpr int kSamples = 4000;
    for (int i = 0; i <= kSamples; ++i) {
      // Horner in Quad, so the sample itself is accurate.
      const Quad s = Quad(i) / kSamples;
      Quad v = Quad(c.back().lo);
      for (int k = degree - 1; k >= 0; --k) v = v * s + Quad(c[k].lo);
      sampled = std::min(sampled, static_cast<double>(v));
    }
    EXPECT_LE(m.minimum.lo, sampled) << "trial " << trial;
    // The true minimum is ≤ every sample and the enclosure is tight to 1e-9 relative, so the
    // upper end exceeds the sampled minimum only by that (sampling only overestimates).
    EXPECT_LE(m.minimum.hi, sampled + 1e-8 * (1.0 + std::abs(sampled))) << "trial " << trial;
    EXPECT_LE(m.minimum.hi - m.minimum.lo, 1e-8 * (1.0 + std::abs(sampled)));
    EXPECT_GE(m.minimum.hi, p.Evaluate(Interval(m.argmin)).lo);
  }
}

TEST(BernsteinBoundTest, IntervalCoefficientsEncloseEveryMember) {
  // p(s) = c − 2s + s², c ∈ [0.9, 1.1]: p(1) = c − 1, so the members have minima in [−0.1, 0.1].
  const IntervalPolynomial p({Interval(0.9, 1.1), Interval(-2.0), Interval(1.0)});
  const PolynomialMinimum m = BoundMinimum(p);
  EXPECT_LE(m.minimum.lo, -0.1);
  EXPECT_GE(m.minimum.hi, -0.1);
}

TEST(BernsteinBoundTest, NonPositiveBandsBracketTheRoots) {
  // (s − 0.4)(s − 0.45) ≤ 0 exactly on [0.4, 0.45].
  const IntervalPolynomial p = IntervalPolynomial::Affine(Interval(-0.4), Interval(1.0)) *
                               IntervalPolynomial::Affine(Interval(-0.45), Interval(1.0));
  const std::vector<NonPositiveBand> bands = NonPositiveBands(p, 1e-7);
  ASSERT_EQ(bands.size(), 1u);
  EXPECT_TRUE(bands[0].proven);
  EXPECT_LE(bands[0].lo, 0.4);
  EXPECT_GE(bands[0].lo, 0.4 - 1e-7);
  EXPECT_GE(bands[0].hi, 0.45);
  EXPECT_LE(bands[0].hi, 0.45 + 1e-7);
  // Positive everywhere: no band.
  EXPECT_TRUE(NonPositiveBands(ShiftedSquare(0.5, 1e-6), 1e-7).empty());
  // Zero at s = 0 exactly (p = s): a proven band at the left end.
  const std::vector<NonPositiveBand> at_zero =
      NonPositiveBands(IntervalPolynomial::Affine(Interval(0.0), Interval(1.0)), 1e-7);
  ASSERT_EQ(at_zero.size(), 1u);
  EXPECT_EQ(at_zero[0].lo, 0.0);
  EXPECT_LE(at_zero[0].hi, 1e-7);
  EXPECT_TRUE(at_zero[0].proven);
  // Two separate bands.
  const IntervalPolynomial two = ShiftedSquare(0.2, -1e-4) * ShiftedSquare(0.7, -1e-4);
  const std::vector<NonPositiveBand> bands2 = NonPositiveBands(two, 1e-8);
  ASSERT_EQ(bands2.size(), 2u);
  EXPECT_NEAR(bands2[0].lo, 0.19, 1e-7);
  EXPECT_NEAR(bands2[0].hi, 0.21, 1e-7);
  EXPECT_NEAR(bands2[1].lo, 0.69, 1e-7);
  EXPECT_NEAR(bands2[1].hi, 0.71, 1e-7);
}

}  // namespace
}  // namespace slung
