#include "stability/bernstein_bound.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <utility>

namespace slung {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Bernstein coefficients of p on a sub-interval [u, v] of [0, 1].
struct Box {
  double u = 0.0;
  double v = 1.0;
  std::vector<Interval> b;
  double lower = 0.0;  // min_i b_i.lo
};

double LowerBound(const std::vector<Interval>& b) {
  double lo = kInf;
  for (const Interval& x : b) lo = std::isnan(x.lo) ? -kInf : std::min(lo, x.lo);
  return lo;
}

double UpperBound(const std::vector<Interval>& b) {
  double hi = -kInf;
  for (const Interval& x : b) hi = std::isnan(x.hi) ? kInf : std::max(hi, x.hi);
  return hi;
}

Box MakeBox(double u, double v, std::vector<Interval> b) {
  Box box{u, v, std::move(b), 0.0};
  box.lower = LowerBound(box.b);
  return box;
}

// de Casteljau at the midpoint: the Bernstein coefficients on both halves. Halving is exact
// (no underflow at these magnitudes); the sums are outward-rounded.
std::pair<Box, Box> Split(const Box& box) {
  const int n = static_cast<int>(box.b.size()) - 1;
  std::vector<Interval> work = box.b;
  std::vector<Interval> left(n + 1), right(n + 1);
  left[0] = work[0];
  right[n] = work[n];
  for (int r = 1; r <= n; ++r) {
    for (int i = 0; i + r <= n; ++i) {
      const Interval s = work[i] + work[i + 1];
      work[i] = Interval(0.5 * s.lo, 0.5 * s.hi);
    }
    left[r] = work[0];
    right[n - r] = work[n - r];
  }
  const double mid = 0.5 * (box.u + box.v);
  return {MakeBox(box.u, mid, std::move(left)), MakeBox(mid, box.v, std::move(right))};
}

struct ByLower {
  bool operator()(const Box& a, const Box& b) const { return a.lower > b.lower; }
};

}  // namespace

PolynomialMinimum BoundMinimum(const IntervalPolynomial& p, double relative_tolerance,
                               int max_boxes) {
  Box root = MakeBox(0.0, 1.0, p.BernsteinCoefficients());
  double scale = 0.0;
  for (const Interval& x : root.b) scale = std::max({scale, std::abs(x.lo), std::abs(x.hi)});
  PolynomialMinimum out;
  double best = kInf;  // smallest proven upper bound of p at a point
  auto consider = [&](const Box& box) {
    if (box.b.front().hi < best) best = box.b.front().hi, out.argmin = box.u;
    if (box.b.back().hi < best) best = box.b.back().hi, out.argmin = box.v;
  };
  consider(root);
  std::priority_queue<Box, std::vector<Box>, ByLower> open;
  double settled = kInf;  // lowest bound of boxes too narrow to split
  open.push(std::move(root));
  out.boxes = 1;
  while (!open.empty()) {
    const double tolerance = std::max(relative_tolerance * std::abs(best), 1e-13 * scale);
    const Box& top = open.top();
    if (best - top.lower <= tolerance || out.boxes >= max_boxes) break;
    if (top.v - top.u <= 1e-15) {
      settled = std::min(settled, top.lower);
      open.pop();
      continue;
    }
    auto [a, b] = Split(top);
    open.pop();
    out.boxes += 2;
    for (Box* child : {&a, &b}) {
      consider(*child);
      if (child->lower < best) open.push(std::move(*child));
    }
  }
  double lower = settled;
  if (!open.empty()) lower = std::min(lower, open.top().lower);
  // Every box dropped had a bound ≥ best, so min p ≥ min(lower, best) and min p ≤ best.
  out.minimum = Interval(std::min(lower, best), best);
  return out;
}

std::vector<NonPositiveBand> NonPositiveBands(const IntervalPolynomial& p, double resolution,
                                              int max_pieces) {
  std::vector<NonPositiveBand> pieces;
  std::vector<Box> stack;
  stack.push_back(MakeBox(0.0, 1.0, p.BernsteinCoefficients()));
  // Depth first, right half pushed first, so pieces come out in increasing s.
  while (!stack.empty()) {
    Box box = std::move(stack.back());
    stack.pop_back();
    if (box.lower > 0.0) continue;
    const bool all_nonpositive = UpperBound(box.b) <= 0.0;
    const bool end_nonpositive = box.b.front().hi <= 0.0 || box.b.back().hi <= 0.0;
    if (all_nonpositive || box.v - box.u <= resolution ||
        static_cast<int>(pieces.size()) >= max_pieces) {
      if (static_cast<int>(pieces.size()) >= max_pieces) box.v = 1.0, stack.clear();
      pieces.push_back({box.u, box.v, all_nonpositive || end_nonpositive});
      continue;
    }
    auto [a, b] = Split(box);
    stack.push_back(std::move(b));
    stack.push_back(std::move(a));
  }
  std::vector<NonPositiveBand> bands;
  for (const NonPositiveBand& piece : pieces) {
    if (!bands.empty() && bands.back().hi == piece.lo) {
      bands.back().hi = piece.hi;
      bands.back().proven = bands.back().proven || piece.proven;
    } else {
      bands.push_back(piece);
    }
  }
  return bands;
}

}  // namespace slung
