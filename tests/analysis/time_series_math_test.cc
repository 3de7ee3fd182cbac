#include "analysis/time_series_math.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace slung {
namespace {

constexpr double kPi = std::numbers::pi;

// Samples f on UniformGrid(t0, t1, dt).
template <class F>
TimeSeries Sample(F f, double t0, double t1, double dt) {
  TimeSeries s(1, {"x"});
  for (double t : UniformGrid(t0, t1, dt)) s.Append(t, Eigen::VectorXd::Constant(1, f(t)));
  return s;
}

TEST(UniformGridTest, EndsExactlyAtFinalTime) {
  const auto g = UniformGrid(0.0, 1.0, 0.1);
  ASSERT_EQ(g.size(), 11u);
  EXPECT_EQ(g.front(), 0.0);
  EXPECT_EQ(g.back(), 1.0);
  for (size_t k = 1; k < g.size(); ++k) EXPECT_NEAR(g[k] - g[k - 1], 0.1, 1e-12);

  const auto h = UniformGrid(0.0, 1.05, 0.1);  // shortened last step
  ASSERT_EQ(h.size(), 12u);
  EXPECT_NEAR(h[10], 1.0, 1e-12);
  EXPECT_EQ(h.back(), 1.05);

  EXPECT_EQ(UniformGrid(2.0, 2.0, 0.1), std::vector<double>{2.0});
  EXPECT_THROW(UniformGrid(0.0, 1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(UniformGrid(1.0, 0.0, 0.1), std::invalid_argument);
}

TEST(InterpolateTest, LinearBetweenSamplesAndRightContinuousAtDuplicates) {
  TimeSeries s(2, {"a", "b"});
  s.Append(0.0, Eigen::Vector2d(0.0, 10.0));
  s.Append(1.0, Eigen::Vector2d(2.0, 10.0));
  s.Append(1.0, Eigen::Vector2d(5.0, 20.0));  // an event logged twice: jump at t = 1
  s.Append(3.0, Eigen::Vector2d(1.0, 0.0));
  EXPECT_DOUBLE_EQ(Interpolate(s, 0, 0.25), 0.5);
  EXPECT_DOUBLE_EQ(Interpolate(s, 0, 1.0), 5.0);
  EXPECT_DOUBLE_EQ(Interpolate(s, 0, 2.0), 3.0);
  EXPECT_DOUBLE_EQ(Interpolate(s, 1, 2.5), 5.0);
  EXPECT_DOUBLE_EQ(Interpolate(s, 0, 3.0), 1.0);
  EXPECT_THROW(Interpolate(s, 0, -0.1), std::out_of_range);
  EXPECT_THROW(Interpolate(s, 0, 3.1), std::out_of_range);
  EXPECT_THROW(Interpolate(s, 2, 1.0), std::out_of_range);
  EXPECT_THROW(Interpolate(TimeSeries(1), 0, 0.0), std::out_of_range);
}

TEST(ResampleTest, LinearSignalIsReproducedExactlyOnAnyGrid) {
  TimeSeries s(2, {"lin", "quad"});
  for (double t : UniformGrid(0.0, 2.0, 0.1)) s.Append(t, Eigen::Vector2d(3.0 * t - 1.0, t * t));
  const TimeSeries r = ResampleUniform(s, 0.037);
  EXPECT_EQ(r.labels(), s.labels());
  EXPECT_EQ(r.time(0), 0.0);
  EXPECT_EQ(r.time(r.size() - 1), 2.0);
  for (int k = 0; k < r.size(); ++k) {
    const double t = r.time(k);
    EXPECT_NEAR(r.value(k, 0), 3.0 * t - 1.0, 1e-12);
    // Chord of t² on a segment of width 0.1 lies at most 0.1²/4 above the parabola.
    EXPECT_GE(r.value(k, 1), t * t - 1e-12);
    EXPECT_LE(r.value(k, 1), t * t + 0.0025 + 1e-12);
  }
  EXPECT_THROW(Resample(s, {0.0, 2.5}), std::out_of_range);
}

TEST(IntegrateTest, LinearFunctionsAreExact) {
  // x = 2t - 1 on [0, 3] crosses zero at t = 1/2.
  const TimeSeries s = Sample([](double t) { return 2.0 * t - 1.0; }, 0.0, 3.0, 0.7);
  EXPECT_NEAR(IntegrateChannel(s, 0, Integrand::kValue), 6.0, 1e-12);
  // ∫|2t-1| = 1/4 + 25/4.
  EXPECT_NEAR(IntegrateChannel(s, 0, Integrand::kAbs), 6.5, 1e-12);
  // ∫(2t-1)² = [(2t-1)³/6] = (125 + 1)/6.
  EXPECT_NEAR(IntegrateChannel(s, 0, Integrand::kSquare), 21.0, 1e-12);
  // ∫ t|2t-1| dt: on [0,1/2] (t - 2t²) -> 1/8 - 1/12 = 1/24; on [1/2,3] (2t² - t) ->
  // (18 - 4.5) - (1/12 - 1/8) = 13.5 + 1/24.
  EXPECT_NEAR(IntegrateChannel(s, 0, Integrand::kTimeAbs), 13.5 + 1.0 / 12.0, 1e-12);
  // A sub-interval, clipped inside segments: ∫_{0.2}^{2.9} (2t-1) dt = [t² - t].
  EXPECT_NEAR(IntegrateChannel(s, 0, Integrand::kValue, 0.2, 2.9), (2.9 * 2.9 - 2.9) - (0.04 - 0.2),
              1e-12);
  EXPECT_NEAR(Trapezoid(s.times(), s.Column(0)), 6.0, 1e-12);
}

TEST(IntegrateTest, AbsSineOverTwoPiIsFour) {
  const TimeSeries s = Sample([](double t) { return std::sin(t); }, 0.0, 2.0 * kPi, 1e-3);
  EXPECT_NEAR(IntegrateChannel(s, 0, Integrand::kAbs), 4.0, 1e-6);
  EXPECT_NEAR(IntegrateChannel(s, 0, Integrand::kValue), 0.0, 1e-9);
  EXPECT_NEAR(IntegrateChannel(s, 0, Integrand::kSquare), kPi, 1e-6);
  // ∫ t|sin t| over [0, 2π] = π + 3π = 4π.
  EXPECT_NEAR(IntegrateChannel(s, 0, Integrand::kTimeAbs), 4.0 * kPi, 1e-5);
}

TEST(IntegrateTest, TimeWeightedExponential) {
  // ∫_0^T t e^{-t} dt = 1 - (1 + T) e^{-T}.
  const double T = 5.0;
  const TimeSeries s = Sample([](double t) { return std::exp(-t); }, 0.0, T, 1e-3);
  EXPECT_NEAR(IntegrateChannel(s, 0, Integrand::kTimeAbs), 1.0 - (1.0 + T) * std::exp(-T), 1e-7);
  EXPECT_NEAR(IntegrateChannel(s, 0, Integrand::kAbs), 1.0 - std::exp(-T), 1e-7);
  EXPECT_NEAR(IntegrateChannel(s, 0, Integrand::kSquare), 0.5 * (1.0 - std::exp(-2.0 * T)), 1e-7);
}

TEST(IntegrateTest, ErrorIsSecondOrderInStep) {
  // Halving h must divide the error by ~4 (order 2) for each integrand.
  const double exact[] = {2.0 /*∫_0^π sin*/, 2.0, kPi / 2.0, kPi};
  const Integrand kinds[] = {Integrand::kValue, Integrand::kAbs, Integrand::kSquare,
                             Integrand::kTimeAbs};
  for (int i = 0; i < 4; ++i) {
    double previous = 0.0;
    for (int level = 0; level < 4; ++level) {
      const double h = kPi / (20.0 * std::pow(2.0, level));
      const TimeSeries s = Sample([](double t) { return std::sin(t); }, 0.0, kPi, h);
      const double error = std::abs(IntegrateChannel(s, 0, kinds[i]) - exact[i]);
      if (level > 0) {
        const double order = std::log2(previous / error);
        EXPECT_NEAR(order, 2.0, 0.05) << "integrand " << i << " level " << level;
      }
      previous = error;
    }
  }
}

TEST(IntegrateTest, SizeMismatchThrows) {
  EXPECT_THROW(Trapezoid({0.0, 1.0}, Eigen::VectorXd::Zero(3)), std::invalid_argument);
  EXPECT_THROW(IntegrateSamples({0.0}, Eigen::VectorXd::Zero(2)), std::invalid_argument);
  EXPECT_EQ(IntegrateSamples({0.0}, Eigen::VectorXd::Ones(1)), 0.0);
}

}  // namespace
}  // namespace slung
