#include "systems/controllers/knot_gain_schedule.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace slung {
namespace {

// Three-point end slope, limited so the end interval stays monotone (Fritsch–Butland / PCHIP).
double EndSlope(double h0, double h1, double d0, double d1) {
  double m = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
  if (m * d0 <= 0.0) {
    m = 0.0;
  } else if (d0 * d1 <= 0.0 && std::abs(m) > 3.0 * std::abs(d0)) {
    m = 3.0 * d0;
  }
  return m;
}

}  // namespace

KnotGainSchedule::KnotGainSchedule(std::vector<GainKnot> knots, Interpolation interpolation)
    : knots_(std::move(knots)), interpolation_(interpolation) {
  if (knots_.empty()) throw std::invalid_argument("KnotGainSchedule: at least one knot required");
  for (size_t i = 0; i < knots_.size(); ++i) {
    const GainKnot& k = knots_[i];
    if (!std::isfinite(k.mass)) {
      throw std::invalid_argument("KnotGainSchedule: knot " + std::to_string(i) +
                                  " mass is not finite");
    }
    if (i > 0 && !(k.mass > knots_[i - 1].mass)) {
      throw std::invalid_argument(
          "KnotGainSchedule: knot masses must be strictly increasing (knot " + std::to_string(i) +
          ")");
    }
    if (!ToVector(k.gains).allFinite()) {
      throw std::invalid_argument("KnotGainSchedule: knot " + std::to_string(i) +
                                  " has a non-finite gain");
    }
    masses_.push_back(k.mass);
    values_.push_back(ToVector(k.gains));
  }
  const size_t n = knots_.size();
  slopes_.assign(n, PositionGainVector::Zero());
  if (interpolation_ == Interpolation::kMonotoneCubic && n >= 2) {
    std::vector<double> h(n - 1);
    std::vector<PositionGainVector> d(n - 1);
    for (size_t i = 0; i + 1 < n; ++i) {
      h[i] = masses_[i + 1] - masses_[i];
      d[i] = (values_[i + 1] - values_[i]) / h[i];
    }
    for (int c = 0; c < kNumPositionGains; ++c) {
      if (n == 2) {
        slopes_[0](c) = slopes_[1](c) = d[0](c);
        continue;
      }
      slopes_[0](c) = EndSlope(h[0], h[1], d[0](c), d[1](c));
      slopes_[n - 1](c) = EndSlope(h[n - 2], h[n - 3], d[n - 2](c), d[n - 3](c));
      for (size_t i = 1; i + 1 < n; ++i) {
        const double a = d[i - 1](c);
        const double b = d[i](c);
        if (a * b <= 0.0) {
          slopes_[i](c) = 0.0;  // local extremum of the data: flat, no overshoot
        } else {
          const double w1 = 2.0 * h[i] + h[i - 1];
          const double w2 = h[i] + 2.0 * h[i - 1];
          slopes_[i](c) = (w1 + w2) / (w1 / a + w2 / b);
        }
      }
    }
  }
}

KnotGainSchedule KnotGainSchedule::Sample(const GainSchedule& schedule,
                                          const std::vector<double>& masses,
                                          Interpolation interpolation) {
  std::vector<GainKnot> knots;
  knots.reserve(masses.size());
  for (double m : masses) knots.push_back({m, schedule.Evaluate(m)});
  return KnotGainSchedule(std::move(knots), interpolation);
}

PositionGains KnotGainSchedule::Evaluate(double m) const {
  const size_t n = masses_.size();
  if (n == 1 || !(m > masses_.front())) return knots_.front().gains;  // also catches NaN
  if (m >= masses_.back()) return knots_.back().gains;
  // Interval i with masses_[i] <= m < masses_[i + 1].
  const size_t i =
      static_cast<size_t>(std::upper_bound(masses_.begin(), masses_.end(), m) - masses_.begin()) -
      1;
  const double h = masses_[i + 1] - masses_[i];
  const double t = (m - masses_[i]) / h;
  if (interpolation_ == Interpolation::kPiecewiseLinear) {
    return GainsFromVector((1.0 - t) * values_[i] + t * values_[i + 1]);
  }
  const double t2 = t * t;
  const double t3 = t2 * t;
  const double h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
  const double h10 = t3 - 2.0 * t2 + t;
  const double h01 = -2.0 * t3 + 3.0 * t2;
  const double h11 = t3 - t2;
  return GainsFromVector(h00 * values_[i] + (h10 * h) * slopes_[i] + h01 * values_[i + 1] +
                         (h11 * h) * slopes_[i + 1]);
}

std::unique_ptr<GainSchedule> KnotGainSchedule::Clone() const {
  return std::make_unique<KnotGainSchedule>(*this);
}

std::string KnotGainSchedule::description() const {
  std::ostringstream os;
  os << knots_.size() << "-knot schedule on [" << masses_.front() << ", " << masses_.back()
     << "] kg, "
     << (interpolation_ == Interpolation::kPiecewiseLinear ? "piecewise linear" : "monotone cubic");
  return os.str();
}

}  // namespace slung
