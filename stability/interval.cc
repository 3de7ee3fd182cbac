#include "stability/interval.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "common/string_format.h"

namespace slung {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Below this magnitude a product's fma residual may itself be rounded (gradual underflow), so
// the result is widened unconditionally.
constexpr double kTiny = 1e-290;

double Down(double x) { return std::nextafter(x, -kInf); }
double Up(double x) { return std::nextafter(x, kInf); }

// The rounded sum s = a + b and the sign of the exact error (a + b) − s (TwoSum, Knuth).
struct Rounded {
  double value;
  double error;
};

Rounded TwoSum(double a, double b) {
  const double s = a + b;
  if (!std::isfinite(s)) return {s, 0.0};
  const double bb = s - a;
  const double e = (a - (s - bb)) + (b - bb);
  return {s, e};
}

Rounded TwoProduct(double a, double b) {
  const double p = a * b;
  if (!std::isfinite(p)) return {p, 0.0};
  if (p != 0.0 && std::abs(p) < kTiny) return {p, std::numeric_limits<double>::quiet_NaN()};
  if (p == 0.0 && a != 0.0 && b != 0.0) return {p, std::numeric_limits<double>::quiet_NaN()};
  return {p, std::fma(a, b, -p)};
}

// a / b rounded, with the sign of the exact error a/b − q (= r/b with r = a − q·b exact).
Rounded TwoQuotient(double a, double b) {
  const double q = a / b;
  if (!std::isfinite(q)) return {q, 0.0};
  if (q != 0.0 && std::abs(q) < kTiny) return {q, std::numeric_limits<double>::quiet_NaN()};
  if (q == 0.0 && a != 0.0) return {q, std::numeric_limits<double>::quiet_NaN()};
  const double r = std::fma(-q, b, a);
  return {q, b > 0.0 ? r : -r};
}

// The lower (upper) end of an enclosure of the exact value behind `r`: a NaN error (unknown
// sign) widens both ways; an overflow goes to the infinity of its side.
double Lower(const Rounded& r) {
  if (std::isnan(r.value)) return r.value;
  if (std::isinf(r.value)) return r.value > 0.0 ? std::numeric_limits<double>::max() : -kInf;
  return (std::isnan(r.error) || r.error < 0.0) ? Down(r.value) : r.value;
}

double Upper(const Rounded& r) {
  if (std::isnan(r.value)) return r.value;
  if (std::isinf(r.value)) return r.value < 0.0 ? -std::numeric_limits<double>::max() : kInf;
  return (std::isnan(r.error) || r.error > 0.0) ? Up(r.value) : r.value;
}

}  // namespace

Interval Interval::Quotient(double p, double q) { return Interval(p) / Interval(q); }

std::string Interval::ToString() const { return StrFormat("[%.17g, %.17g]", lo, hi); }

Interval operator+(const Interval& a, const Interval& b) {
  return {Lower(TwoSum(a.lo, b.lo)), Upper(TwoSum(a.hi, b.hi))};
}

Interval operator-(const Interval& a) { return {-a.hi, -a.lo}; }

Interval operator-(const Interval& a, const Interval& b) { return a + (-b); }

Interval operator*(const Interval& a, const Interval& b) {
  if (a.IsPoint() && b.IsPoint()) {
    const Rounded p = TwoProduct(a.lo, b.lo);
    return {Lower(p), Upper(p)};
  }
  const double xs[2] = {a.lo, a.hi};
  const double ys[2] = {b.lo, b.hi};
  Interval out{kInf, -kInf};
  for (double x : xs) {
    for (double y : ys) {
      const Rounded p = TwoProduct(x, y);
      const double lo = Lower(p), hi = Upper(p);
      if (std::isnan(lo) || std::isnan(hi)) {
        return {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
      }
      out.lo = std::min(out.lo, lo);
      out.hi = std::max(out.hi, hi);
    }
  }
  return out;
}

Interval operator/(const Interval& a, const Interval& b) {
  if (!(b.lo > 0.0 || b.hi < 0.0)) {
    throw std::domain_error("interval division by an interval containing 0");
  }
  const double xs[2] = {a.lo, a.hi};
  const double ys[2] = {b.lo, b.hi};
  Interval out{kInf, -kInf};
  for (double x : xs) {
    for (double y : ys) {
      const Rounded q = TwoQuotient(x, y);
      out.lo = std::min(out.lo, Lower(q));
      out.hi = std::max(out.hi, Upper(q));
    }
  }
  return out;
}

Interval Hull(const Interval& a, const Interval& b) {
  return {std::min(a.lo, b.lo), std::max(a.hi, b.hi)};
}

}  // namespace slung
