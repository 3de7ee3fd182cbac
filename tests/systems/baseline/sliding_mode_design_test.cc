// The sliding-mode design: closed-form gains place the in-layer poles, the match to the
// var-param closed loop at hover, and the designs it refuses.
#include "systems/baseline/sliding_mode_design.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <complex>
#include <stdexcept>
#include <vector>

#include "stability/closed_loop_matrix.h"
#include "systems/baseline/sliding_mode_control_law.h"
#include "systems/controllers/paper_gain_schedule.h"
#include "systems/plant/slung_load_dynamics.h"
#include "tests/systems/baseline/manual_sliding_mode_design.h"

namespace slung {
namespace {

using test::ManualDesign;
constexpr double kG = test::kSmcGravity;
constexpr double kL = test::kSmcCableLength;

// Sorted roots of a polynomial given highest power first.
std::vector<std::complex<double>> Roots(const Eigen::VectorXd& c) {
  const int n = static_cast<int>(c.size()) - 1;
  Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(n, n);
  for (int j = 0; j < n; ++j) companion(0, j) = -c[j + 1] / c[0];
  for (int i = 1; i < n; ++i) companion(i, i - 1) = 1.0;
  const Eigen::VectorXcd e = Eigen::EigenSolver<Eigen::MatrixXd>(companion, false).eigenvalues();
  std::vector<std::complex<double>> r(e.data(), e.data() + e.size());
  std::sort(r.begin(), r.end(), [](auto a, auto b) {
    return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
  });
  return r;
}

std::vector<std::complex<double>> SortedEigenvalues(const Eigen::MatrixXd& a) {
  const Eigen::VectorXcd e = Eigen::EigenSolver<Eigen::MatrixXd>(a, false).eigenvalues();
  std::vector<std::complex<double>> r(e.data(), e.data() + e.size());
  std::sort(r.begin(), r.end(), [](auto a, auto b) {
    return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
  });
  return r;
}

void ExpectSameSpectrum(const std::vector<std::complex<double>>& a,
                        const std::vector<std::complex<double>>& b, double tol) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(a[i].real(), b[i].real(), tol) << i;
    EXPECT_NEAR(std::abs(a[i].imag()), std::abs(b[i].imag()), tol) << i;
  }
}

SlidingModeControlLaw::StateVector Hover(const Eigen::Vector3d& p) {
  return SlungLoadDynamics::MakeState(p, Eigen::Vector3d::Zero(),
                                      SlungLoadDynamics::SwingVector::Zero());
}

// The in-layer law, linearised numerically from Compute() at hover, closed around the
// acceleration-commanded plant ë = v, θ̈ = −(g/L)θ − v/L (the quadrotor as a pivot whose
// acceleration the controller sets; docs/baseline.md §2), has the poles the design asked for.
TEST(SlidingModeDesignTest, ClosedFormGainsPlaceTheInLayerPoles) {
  const SlidingModeDesign d = ManualDesign();
  const SlidingModeControlLaw smc(ControllerModel{}, DesignSlidingModeGains(d, kL, kG));
  const Eigen::Vector3d p0(0.2, -0.3, 1.0);
  ReferenceSample ref;
  ref.position = p0;
  const double mass = 0.7;
  // Perturb (e, ė, θ, θ̇) of each horizontal axis; θ_x = β, θ_y = −α.
  for (int axis = 0; axis < 2; ++axis) {
    Eigen::Matrix<double, 1, 4> gain;
    for (int j = 0; j < 4; ++j) {
      const double h = 1e-6;
      double v[2];
      for (int side = 0; side < 2; ++side) {
        const double delta = side == 0 ? h : -h;
        Eigen::Vector3d pos = p0, vel = Eigen::Vector3d::Zero();
        SlungLoadDynamics::SwingVector swing = SlungLoadDynamics::SwingVector::Zero();
        const double angle_sign = axis == 0 ? 1.0 : -1.0;  // θ_y = −α
        if (j == 0) pos[axis] += delta;
        if (j == 1) vel[axis] += delta;
        if (j == 2) swing[axis == 0 ? 1 : 0] = angle_sign * delta;
        if (j == 3) swing[axis == 0 ? 3 : 2] = angle_sign * delta;
        PositionControlOutput out;
        smc.Compute(SlungLoadDynamics::MakeState(pos, vel, swing), ref, mass, &out);
        v[side] = out.u_q[axis];
      }
      gain(j) = (v[0] - v[1]) / (2.0 * h);
    }
    Eigen::Matrix4d a = Eigen::Matrix4d::Zero();
    a(0, 1) = 1.0;
    a.row(1) = gain;
    a(2, 3) = 1.0;
    a.row(3) = -gain / kL;
    a(3, 2) -= kG / kL;
    ExpectSameSpectrum(SortedEigenvalues(a), Roots(SmcHorizontalPolynomial(d)), 1e-5);
  }
  // Vertical: v_z = −(λ_z + κ_z) ė_z − λ_z κ_z e_z inside the layer.
  const SlidingModeGains g = DesignSlidingModeGains(d, kL, kG);
  PositionControlOutput up, down;
  smc.Compute(Hover(p0 + Eigen::Vector3d(0, 0, 1e-6)), ref, mass, &up);
  smc.Compute(Hover(p0 - Eigen::Vector3d(0, 0, 1e-6)), ref, mass, &down);
  const double kappa_z = g.switching_gain.z() / g.boundary_layer.z();
  EXPECT_NEAR((up.u_q.z() - down.u_q.z()) / 2e-6, -d.vertical_bandwidth * kappa_z, 1e-6);
  EXPECT_NEAR(kappa_z, d.vertical_reaching_rate, 1e-12);
}

// MatchVarParamAtHover gives the SMC exactly the var-param controller's linearised closed loop,
// checked against the eigenvalues of design/'s A2 blocks (an independent derivation).
TEST(SlidingModeDesignTest, MatchGivesTheVarParamClosedLoopAtHover) {
  const PaperGainSchedule schedule;
  for (double m : {0.5, 0.75, 1.0}) {
    const PositionGains k = schedule.Evaluate(m);
    const SlidingModeDesign d = MatchVarParamAtHover(k, kL, kG, Eigen::Vector3d::Ones());
    const auto expected = SortedEigenvalues(XBetaBlock(k, kL, kG));
    ExpectSameSpectrum(Roots(SmcHorizontalPolynomial(d)), expected, 1e-9);
    ExpectSameSpectrum(Roots(VarParamHorizontalPolynomial(k, kL, kG)), expected, 1e-9);
    ExpectSameSpectrum(Roots(SmcHorizontalPolynomial(d)), SortedEigenvalues(YAlphaBlock(k, kL, kG)),
                       1e-9);
    EXPECT_LT(d.position_bandwidth, d.horizontal_reaching_rate);  // slow pole on the surface
    EXPECT_GT(d.swing_damping, 0.0);
    EXPECT_LT(d.swing_damping, 1.0);
    const auto vertical = SortedEigenvalues(VerticalBlock(k));
    EXPECT_NEAR(vertical[0].real(), -d.vertical_reaching_rate, 1e-9);
    EXPECT_NEAR(vertical[1].real(), -d.vertical_bandwidth, 1e-9);
  }
  PositionGains unstable = schedule.Evaluate(0.5);
  unstable.kdq.x() = -1.0;
  EXPECT_THROW(MatchVarParamAtHover(unstable, kL, kG, Eigen::Vector3d::Ones()),
               std::invalid_argument);
}

TEST(SlidingModeDesignTest, RejectsBadDesigns) {
  SlidingModeDesign d = ManualDesign();
  d.swing_damping = 1.0;
  EXPECT_THROW(DesignSlidingModeGains(d, kL, kG), std::invalid_argument);
  d = ManualDesign();
  d.switching_gain.z() = 0.0;
  EXPECT_THROW(DesignSlidingModeGains(d, kL, kG), std::invalid_argument);
  d = ManualDesign();
  d.position_bandwidth = -1.0;
  EXPECT_THROW(DesignSlidingModeGains(d, kL, kG), std::invalid_argument);
}

}  // namespace
}  // namespace slung
