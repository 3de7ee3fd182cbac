#pragma once

#include <vector>

#include "stability/interval.h"

namespace slung {

/// A polynomial p(s) = Σ c_k s^k with interval coefficients: it stands for every polynomial
/// whose coefficients lie in the c_k. All arithmetic is outward-rounded (Interval), so an
/// expression built from enclosures of exact data encloses the exact polynomial.
class IntervalPolynomial {
 public:
  IntervalPolynomial() : c_{Interval(0.0)} {}
  /// The constant c.
  IntervalPolynomial(Interval c) : c_{c} {}  // NOLINT(runtime/explicit): a constant polynomial
  explicit IntervalPolynomial(std::vector<Interval> coefficients);
  /// a + b s.
  static IntervalPolynomial Affine(Interval a, Interval b);

  int degree() const { return static_cast<int>(c_.size()) - 1; }
  const std::vector<Interval>& coefficients() const { return c_; }

  /// An enclosure of p(x) (Horner).
  Interval Evaluate(Interval x) const;
  /// An enclosure of p(q(s)): the composition, as a polynomial in s.
  IntervalPolynomial Compose(const IntervalPolynomial& q) const;
  /// The Bernstein coefficients b_0 … b_n of degree n = degree() on s ∈ [0, 1]:
  /// p(s) = Σ b_i C(n, i) s^i (1 − s)^(n−i), b_i = Σ_{j≤i} C(i, j)/C(n, j) c_j.
  std::vector<Interval> BernsteinCoefficients() const;

  friend IntervalPolynomial operator+(const IntervalPolynomial& a, const IntervalPolynomial& b);
  friend IntervalPolynomial operator-(const IntervalPolynomial& a, const IntervalPolynomial& b);
  friend IntervalPolynomial operator*(const IntervalPolynomial& a, const IntervalPolynomial& b);

 private:
  std::vector<Interval> c_;
};

}  // namespace slung
