#include "analysis/time_series_math.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace slung {
namespace {

double Tolerance(double t) { return 1e-9 * std::max(1.0, std::abs(t)); }

// ∫ over [ta, tb] of t·|x| where x is linear from a to b and does not change sign.
double TimeAbsSameSign(double ta, double tb, double a, double b) {
  return (tb - ta) * (std::abs(a) * (2.0 * ta + tb) + std::abs(b) * (ta + 2.0 * tb)) / 6.0;
}

bool SignChange(double a, double b) { return (a < 0.0 && b > 0.0) || (a > 0.0 && b < 0.0); }

// Exact integral of f(t, x(t)) over one segment on which x is linear from a (at ta) to b (tb).
template <Integrand kIntegrand>
double SegmentIntegral(double ta, double tb, double a, double b) {
  const double h = tb - ta;
  if (h <= 0.0) return 0.0;
  if constexpr (kIntegrand == Integrand::kValue) {
    return 0.5 * h * (a + b);
  } else if constexpr (kIntegrand == Integrand::kAbs) {
    if (!SignChange(a, b)) return 0.5 * h * (std::abs(a) + std::abs(b));
    return 0.5 * h * (a * a + b * b) / (std::abs(a) + std::abs(b));
  } else if constexpr (kIntegrand == Integrand::kSquare) {
    return h * (a * a + a * b + b * b) / 3.0;
  } else {
    if (!SignChange(a, b)) return TimeAbsSameSign(ta, tb, a, b);
    const double tc = ta + h * std::abs(a) / (std::abs(a) + std::abs(b));
    return TimeAbsSameSign(ta, tc, a, 0.0) + TimeAbsSameSign(tc, tb, 0.0, b);
  }
}

double Lerp(double ta, double tb, double a, double b, double t) {
  if (tb <= ta) return b;
  const double s = (t - ta) / (tb - ta);
  return a + s * (b - a);
}

void CheckSizes(const std::vector<double>& t, const Eigen::Ref<const Eigen::VectorXd>& x,
                const char* who) {
  if (static_cast<Eigen::Index>(t.size()) != x.size()) {
    throw std::invalid_argument(std::string(who) + ": " + std::to_string(t.size()) + " times but " +
                                std::to_string(x.size()) + " values");
  }
}

}  // namespace

std::vector<double> UniformGrid(double t0, double t1, double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    throw std::invalid_argument("UniformGrid: step must be positive and finite, got " +
                                std::to_string(dt));
  }
  if (!(t1 >= t0) || !std::isfinite(t0) || !std::isfinite(t1)) {
    throw std::invalid_argument("UniformGrid: need finite t0 <= t1, got [" + std::to_string(t0) +
                                ", " + std::to_string(t1) + "]");
  }
  const double steps = (t1 - t0) / dt;
  long n = static_cast<long>(std::floor(steps));
  if (steps - static_cast<double>(n) > 1.0 - 1e-9) ++n;  // rounding just below an integer
  std::vector<double> grid;
  grid.reserve(static_cast<size_t>(n) + 2);
  for (long k = 0; k <= n; ++k) grid.push_back(t0 + static_cast<double>(k) * dt);
  // The final point is t1 itself; drop a preceding point that would leave a sliver step.
  if (!grid.empty() && t1 - grid.back() < 1e-9 * dt) grid.pop_back();
  grid.push_back(t1);
  return grid;
}

double Interpolate(const TimeSeries& series, int column, double t) {
  if (series.empty()) throw std::out_of_range("Interpolate: empty time series");
  if (column < 0 || column >= series.width()) {
    throw std::out_of_range("Interpolate: column " + std::to_string(column) + " of width " +
                            std::to_string(series.width()));
  }
  const std::vector<double>& times = series.times();
  const double first = times.front();
  const double last = times.back();
  if (t < first - Tolerance(t) || t > last + Tolerance(t)) {
    throw std::out_of_range("Interpolate: t = " + std::to_string(t) + " outside [" +
                            std::to_string(first) + ", " + std::to_string(last) + "]");
  }
  if (t <= first) {
    // Among samples at the first time, the last one (right-continuity).
    const auto it = std::upper_bound(times.begin(), times.end(), first);
    return series.value(static_cast<int>(it - times.begin()) - 1, column);
  }
  if (t >= last) return series.value(series.size() - 1, column);
  const auto it = std::upper_bound(times.begin(), times.end(), t);
  const int k = static_cast<int>(it - times.begin()) - 1;  // last sample with time <= t
  return Lerp(times[k], times[k + 1], series.value(k, column), series.value(k + 1, column), t);
}

TimeSeries Resample(const TimeSeries& series, const std::vector<double>& grid) {
  TimeSeries out(series.width(), series.labels());
  out.Reserve(static_cast<int>(grid.size()));
  Eigen::VectorXd row(series.width());
  for (double t : grid) {
    for (int c = 0; c < series.width(); ++c) row[c] = Interpolate(series, c, t);
    out.Append(t, row);
  }
  return out;
}

TimeSeries ResampleUniform(const TimeSeries& series, double dt) {
  if (series.empty()) throw std::out_of_range("ResampleUniform: empty time series");
  return Resample(series, UniformGrid(series.times().front(), series.times().back(), dt));
}

double Trapezoid(const std::vector<double>& t, const Eigen::Ref<const Eigen::VectorXd>& y) {
  CheckSizes(t, y, "Trapezoid");
  double sum = 0.0;
  for (size_t k = 0; k + 1 < t.size(); ++k) sum += 0.5 * (t[k + 1] - t[k]) * (y[k] + y[k + 1]);
  return sum;
}

namespace {

// The sum over the samples' segments clipped to [t_begin, t_end], for one integrand: the
// metrics call this for every channel of every flight of a sweep.
template <Integrand kIntegrand>
double SumSegments(const std::vector<double>& t, const Eigen::Ref<const Eigen::VectorXd>& x,
                   double t_begin, double t_end) {
  double sum = 0.0;
  for (size_t k = 0; k + 1 < t.size(); ++k) {
    const double ta = t[k];
    const double tb = t[k + 1];
    const double lo = std::max(ta, t_begin);
    const double hi = std::min(tb, t_end);
    if (!(hi > lo)) continue;
    const double a = lo == ta ? x[k] : Lerp(ta, tb, x[k], x[k + 1], lo);
    const double b = hi == tb ? x[k + 1] : Lerp(ta, tb, x[k], x[k + 1], hi);
    sum += SegmentIntegral<kIntegrand>(lo, hi, a, b);
  }
  return sum;
}

}  // namespace

double IntegrateSamplesBetween(const std::vector<double>& t,
                               const Eigen::Ref<const Eigen::VectorXd>& x, Integrand integrand,
                               double t_begin, double t_end) {
  CheckSizes(t, x, "IntegrateSamples");
  switch (integrand) {
    case Integrand::kValue:
      return SumSegments<Integrand::kValue>(t, x, t_begin, t_end);
    case Integrand::kAbs:
      return SumSegments<Integrand::kAbs>(t, x, t_begin, t_end);
    case Integrand::kSquare:
      return SumSegments<Integrand::kSquare>(t, x, t_begin, t_end);
    case Integrand::kTimeAbs:
      return SumSegments<Integrand::kTimeAbs>(t, x, t_begin, t_end);
  }
  return 0.0;
}

double IntegrateSamples(const std::vector<double>& t, const Eigen::Ref<const Eigen::VectorXd>& x,
                        Integrand integrand) {
  return IntegrateSamplesBetween(t, x, integrand, -1e300, 1e300);
}

double IntegrateChannel(const TimeSeries& series, int column, Integrand integrand, double t_begin,
                        double t_end) {
  return IntegrateSamplesBetween(series.times(), series.Column(column), integrand, t_begin, t_end);
}

}  // namespace slung
