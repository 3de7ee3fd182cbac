#pragma once

// Test-only helpers shared by tests/design/*.

#include <Eigen/Dense>
#include <complex>
#include <limits>
#include <random>
#include <vector>

#include "systems/controllers/gain_schedule.h"

namespace slung::testing {

/// max over a of the distance to its partner in b, pairing each eigenvalue of a with the
/// nearest unused one of b (a multiset comparison that does not depend on sort order).
inline double EigenvalueSetDistance(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b) {
  if (a.size() != b.size()) return std::numeric_limits<double>::infinity();
  std::vector<bool> used(b.size(), false);
  double worst = 0.0;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    double best = std::numeric_limits<double>::infinity();
    Eigen::Index best_j = -1;
    for (Eigen::Index j = 0; j < b.size(); ++j) {
      if (used[j]) continue;
      const double d = std::abs(a(i) - b(j));
      if (d < best) {
        best = d;
        best_j = j;
      }
    }
    used[best_j] = true;
    worst = std::max(worst, best);
  }
  return worst;
}

/// Coefficients c (c(0) = 1, then descending powers) of ∏ (λ − λ_i), real parts.
inline Eigen::VectorXd MonicPolynomialFromRoots(const Eigen::VectorXcd& roots) {
  std::vector<std::complex<double>> c{1.0};
  for (Eigen::Index i = 0; i < roots.size(); ++i) {
    std::vector<std::complex<double>> next(c.size() + 1, 0.0);
    for (std::size_t k = 0; k < c.size(); ++k) {
      next[k] += c[k];
      next[k + 1] -= roots(i) * c[k];
    }
    c = next;
  }
  Eigen::VectorXd out(c.size());
  for (std::size_t k = 0; k < c.size(); ++k) out(k) = c[k].real();
  return out;
}

/// Random gains, each component uniform in [lo, hi].
inline PositionGains RandomGains(std::mt19937* rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  PositionGains k;
  for (int i = 0; i < 3; ++i) {
    k.kpq(i) = u(*rng);
    k.kdq(i) = u(*rng);
  }
  for (int i = 0; i < 2; ++i) {
    k.kpl(i) = u(*rng);
    k.kdl(i) = u(*rng);
  }
  k.km = std::abs(u(*rng));
  return k;
}

}  // namespace slung::testing
