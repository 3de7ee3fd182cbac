#pragma once

#include <string>

namespace slung {

/// A closed interval [lo, hi] of reals with outward-rounded arithmetic: every operation returns
/// an interval that contains the exact result for all operands in its arguments. Rounding is
/// detected with error-free transformations (TwoSum; the fused multiply-add residual of a
/// product or quotient), so an exact operation stays exact (e.g. 0 · x = [0, 0]) and an inexact
/// one widens by one ulp in the direction of the error. No rounding-mode changes are needed.
/// Results that overflow become [−∞, +∞] on that side; a NaN operand gives an empty (NaN)
/// interval, which every bound test treats as undecided.
struct Interval {
  double lo = 0.0;
  double hi = 0.0;

  Interval() = default;
  /// The degenerate interval [x, x] (x is exactly representable).
  Interval(double x) : lo(x), hi(x) {}  // NOLINT(runtime/explicit): a point is an interval
  Interval(double lower, double upper) : lo(lower), hi(upper) {}

  /// An enclosure of the rational p / q (e.g. Quotient(6, 10) ∋ 0.6).
  static Interval Quotient(double p, double q);

  bool IsPoint() const { return lo == hi; }
  bool Contains(double x) const { return lo <= x && x <= hi; }
  double Mid() const { return 0.5 * lo + 0.5 * hi; }
  std::string ToString() const;
};

Interval operator+(const Interval& a, const Interval& b);
Interval operator-(const Interval& a, const Interval& b);
Interval operator-(const Interval& a);
Interval operator*(const Interval& a, const Interval& b);
/// Division by an interval that does not contain 0 (throws std::domain_error otherwise).
Interval operator/(const Interval& a, const Interval& b);
/// The convex hull of a and b.
Interval Hull(const Interval& a, const Interval& b);

}  // namespace slung
