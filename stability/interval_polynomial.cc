#include "stability/interval_polynomial.h"

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace slung {
namespace {

// C(n, k) as a double: exact for the small degrees used here (n ≤ 60).
double Binomial(int n, int k) {
  double b = 1.0;
  for (int i = 1; i <= k; ++i) b = b * (n - k + i) / i;
  return b;
}

}  // namespace

IntervalPolynomial::IntervalPolynomial(std::vector<Interval> coefficients)
    : c_(std::move(coefficients)) {
  if (c_.empty()) c_.push_back(Interval(0.0));
}

IntervalPolynomial IntervalPolynomial::Affine(Interval a, Interval b) {
  return IntervalPolynomial(std::vector<Interval>{a, b});
}

Interval IntervalPolynomial::Evaluate(Interval x) const {
  Interval r = c_.back();
  for (int k = degree() - 1; k >= 0; --k) r = r * x + c_[k];
  return r;
}

IntervalPolynomial IntervalPolynomial::Compose(const IntervalPolynomial& q) const {
  IntervalPolynomial r(c_.back());
  for (int k = degree() - 1; k >= 0; --k) r = r * q + IntervalPolynomial(c_[k]);
  return r;
}

std::vector<Interval> IntervalPolynomial::BernsteinCoefficients() const {
  const int n = degree();
  if (n > 60) throw std::invalid_argument("BernsteinCoefficients: degree above 60");
  std::vector<Interval> b(n + 1, Interval(0.0));
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= i; ++j) {
      b[i] = b[i] + Interval::Quotient(Binomial(i, j), Binomial(n, j)) * c_[j];
    }
  }
  return b;
}

IntervalPolynomial operator+(const IntervalPolynomial& a, const IntervalPolynomial& b) {
  std::vector<Interval> c(std::max(a.c_.size(), b.c_.size()), Interval(0.0));
  for (size_t i = 0; i < a.c_.size(); ++i) c[i] = c[i] + a.c_[i];
  for (size_t i = 0; i < b.c_.size(); ++i) c[i] = c[i] + b.c_[i];
  return IntervalPolynomial(std::move(c));
}

IntervalPolynomial operator-(const IntervalPolynomial& a, const IntervalPolynomial& b) {
  std::vector<Interval> c(std::max(a.c_.size(), b.c_.size()), Interval(0.0));
  for (size_t i = 0; i < a.c_.size(); ++i) c[i] = c[i] + a.c_[i];
  for (size_t i = 0; i < b.c_.size(); ++i) c[i] = c[i] - b.c_[i];
  return IntervalPolynomial(std::move(c));
}

IntervalPolynomial operator*(const IntervalPolynomial& a, const IntervalPolynomial& b) {
  std::vector<Interval> c(a.c_.size() + b.c_.size() - 1, Interval(0.0));
  for (size_t i = 0; i < a.c_.size(); ++i) {
    for (size_t j = 0; j < b.c_.size(); ++j) c[i + j] = c[i + j] + a.c_[i] * b.c_[j];
  }
  return IntervalPolynomial(std::move(c));
}

}  // namespace slung
