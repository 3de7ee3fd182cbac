// Tracked eigenvalues follow smooth curves however the solver (or a sort) ordered them.
#include "stability/eigenvalue_tracking.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <complex>
#include <random>
#include <stdexcept>

namespace slung {
namespace {

using C = std::complex<double>;

// Four known smooth curves over t in [0, 1]: a complex pair whose real part crosses a real
// eigenvalue's twice, and a second real eigenvalue crossing the first one.
Eigen::VectorXcd Curves(double t) {
  Eigen::VectorXcd e(4);
  e << C(-1.0 + 0.8 * t, 2.0 - t), C(-1.0 + 0.8 * t, -(2.0 - t)), C(-0.2 - 1.5 * t * t, 0.0),
      C(-1.8 + 2.0 * t, 0.0);
  return e;
}

TEST(EigenvalueTrackingTest, RecoversSmoothCurvesFromShuffledSpectra) {
  std::mt19937 random(7);
  std::vector<Eigen::VectorXcd> truth, shuffled;
  for (int k = 0; k <= 100; ++k) {
    truth.push_back(Curves(k / 100.0));
    Eigen::VectorXcd s = truth.back();
    std::shuffle(s.data(), s.data() + s.size(), random);
    shuffled.push_back(s);
  }
  const std::vector<Eigen::VectorXcd> tracked = TrackEigenvalues(shuffled);
  ASSERT_EQ(tracked.size(), truth.size());
  // The first spectrum is sorted by decreasing real part: -0.2, the pair (+imaginary first),
  // -1.8; each tracked entry then stays on its true curve through the crossings.
  const int curve_of[4] = {2, 0, 1, 3};
  for (size_t k = 0; k < truth.size(); ++k) {
    for (int i = 0; i < 4; ++i) {
      EXPECT_LT(std::abs(tracked[k][i] - truth[k][curve_of[i]]), 1e-12) << "k " << k << " i " << i;
    }
  }
}

TEST(EigenvalueTrackingTest, SortingWouldHaveSwappedCurves) {
  // The shuffled input is not trivially tracked: sorting by real part alone jumps at the
  // crossings (the failure the tracking avoids).
  double largest_sorted_step = 0.0;
  Eigen::VectorXcd previous;
  for (int k = 0; k <= 100; ++k) {
    Eigen::VectorXcd s = Curves(k / 100.0);
    std::sort(s.data(), s.data() + 4, [](C a, C b) { return a.real() > b.real(); });
    if (k > 0)
      largest_sorted_step = std::max(largest_sorted_step, (s - previous).cwiseAbs().maxCoeff());
    previous = s;
  }
  EXPECT_GT(largest_sorted_step, 0.5);
}

TEST(EigenvalueTrackingTest, RejectsMixedSizes) {
  EXPECT_THROW(TrackEigenvalues({Eigen::VectorXcd::Zero(2), Eigen::VectorXcd::Zero(3)}),
               std::invalid_argument);
  EXPECT_TRUE(TrackEigenvalues({}).empty());
}

}  // namespace
}  // namespace slung
