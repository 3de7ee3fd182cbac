#include "stability/eigenvalue_tracking.h"

#include <algorithm>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace slung {

std::vector<Eigen::VectorXcd> TrackEigenvalues(std::vector<Eigen::VectorXcd> spectra) {
  if (spectra.empty()) return spectra;
  const Eigen::Index n = spectra.front().size();
  if (n > 8) throw std::invalid_argument("TrackEigenvalues: more than 8 eigenvalues");
  for (const Eigen::VectorXcd& s : spectra) {
    if (s.size() != n) throw std::invalid_argument("TrackEigenvalues: spectra of different sizes");
  }
  Eigen::VectorXcd& first = spectra.front();
  std::sort(first.data(), first.data() + n, [](const auto& a, const auto& b) {
    return a.real() != b.real() ? a.real() > b.real() : a.imag() > b.imag();
  });
  std::vector<int> order(static_cast<size_t>(n));
  std::vector<int> best(static_cast<size_t>(n));
  for (size_t k = 1; k < spectra.size(); ++k) {
    const Eigen::VectorXcd predicted =
        k == 1 ? Eigen::VectorXcd(spectra[0])
               : Eigen::VectorXcd(2.0 * spectra[k - 1] - spectra[k - 2]);
    const Eigen::VectorXcd current = spectra[k];
    std::iota(order.begin(), order.end(), 0);
    double best_cost = std::numeric_limits<double>::infinity();
    do {
      double cost = 0.0;
      for (Eigen::Index i = 0; i < n && cost < best_cost; ++i) {
        cost += std::abs(current[order[static_cast<size_t>(i)]] - predicted[i]);
      }
      if (cost < best_cost) {
        best_cost = cost;
        best = order;
      }
    } while (std::next_permutation(order.begin(), order.end()));
    for (Eigen::Index i = 0; i < n; ++i) spectra[k][i] = current[best[static_cast<size_t>(i)]];
  }
  return spectra;
}

}  // namespace slung
