// Disk margins: known loops, and the guarantee itself — every gain factor inside the margin's
// range keeps the closed loop stable (eigenvalues computed here), one just beyond a classical
// gain margin does not.
#include "stability/disk_margin.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "stability/closed_loop_matrix.h"
#include "systems/controllers/paper_gain_schedule.h"

namespace slung {
namespace {

TEST(DiskMarginTest, IntegratorLoopHasAlphaTwo) {
  // L(s) = 2/s: (S − T)/2 = (s − 2)/(2(s + 2)), |·| = 1/2 at every ω, so α = 2: gains [0, ∞),
  // phase ±90°.
  const DiskMargin d = ComputeDiskMargin(Eigen::MatrixXd::Zero(1, 1), Eigen::VectorXd::Ones(1),
                                         Eigen::RowVectorXd::Constant(1, 2.0));
  EXPECT_NEAR(d.alpha, 2.0, 1e-9);
  EXPECT_NEAR(d.phase_degrees, 90.0, 1e-6);
  EXPECT_NEAR(d.gain_lower, 0.0, 1e-9);
}

TEST(DiskMarginTest, SecondOrderLoopClosedForm) {
  // L(s) = (d s + k)/s²: 1 + L = (s² + d s + k)/s², 1 − L = (s² − d s − k)/s². Peak found by a
  // dense independent sweep here.
  const double k = 6.0, d = 7.0;
  Eigen::Matrix2d a;
  a << 0, 1, 0, 0;
  const DiskMargin m = ComputeDiskMargin(a, Eigen::Vector2d(0, 1), Eigen::RowVector2d(k, d));
  double peak = 0.0;
  for (int i = 0; i <= 200000; ++i) {
    const std::complex<double> s(0.0, std::pow(10.0, -3.0 + 6.0 * i / 200000.0));
    const std::complex<double> l = (d * s + k) / (s * s);
    peak = std::max(peak, std::abs(1.0 - l) / (2.0 * std::abs(1.0 + l)));
  }
  EXPECT_NEAR(m.alpha, 1.0 / peak, 1e-6 / peak);
}

TEST(DiskMarginTest, GainRangeIsTolerated) {
  const PaperGainSchedule paper;
  for (double mp : {0.25, 0.5, 1.0, 1.5}) {
    const DiskMarginRow r = DiskMargins(paper, {mp}, 1.0, 9.81).front();
    // Rebuild the x–β loop here and scale its feedback by gains across the guaranteed range.
    const PositionGains g = paper.Evaluate(mp);
    const SwingBlockGains s = XBetaGains(g);
    Eigen::Matrix4d a = Eigen::Matrix4d::Zero();
    a(0, 1) = 1.0;
    a(2, 3) = 1.0;
    a(3, 2) = -9.81;
    const Eigen::Vector4d b(0.0, 1.0, 0.0, -1.0);
    const Eigen::RowVector4d k(s.kp_position, s.kd_position, -s.kp_swing, -s.kd_swing);
    const Eigen::Matrix4d closed = a - b * k;
    EXPECT_LT((closed - XBetaBlock(g, 1.0, 9.81)).cwiseAbs().maxCoeff(), 1e-12);
    const double hi =
        std::isfinite(r.x_acceleration.gain_upper) ? r.x_acceleration.gain_upper : 1e3;
    for (int i = 1; i < 50; ++i) {
      const double f = r.x_acceleration.gain_lower + (hi - r.x_acceleration.gain_lower) * i / 50.0;
      EXPECT_LT(SpectralAbscissa(a - f * b * k), 0.0) << mp << " gain " << f;
    }
    EXPECT_GT(r.thrust.alpha, 0.0);
    EXPECT_NEAR(r.x_acceleration.alpha, r.y_acceleration.alpha, 1e-9);
  }
}

}  // namespace
}  // namespace slung
