#include "stability/augmented_closed_loop.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <string>

#include "stability/routh_hurwitz.h"
#include "tests/stability/design_test_util.h"
#include "tests/stability/reference_closed_loop.h"

namespace slung {
namespace {

using testing::EigenvalueSetDistance;
using testing::ReferenceClosedLoop;
using testing::Table2Gains;
using testing::Vector11d;

// Table 2 with deliberately steep extra slopes dK/dm, so that a slope term that wrongly
// survived the linearisation would be visible.
PositionGains SteepGains(double m) {
  PositionGains k = Table2Gains(m);
  k.kpq += Eigen::Vector3d(3.0, -2.0, 5.0) * (m - 0.7);
  k.kdq += Eigen::Vector3d(-4.0, 2.0, 6.0) * (m - 0.7);
  k.kpl += Eigen::Vector2d(7.0, -3.0) * (m - 0.7);
  k.kdl += Eigen::Vector2d(-2.0, 5.0) * (m - 0.7);
  return k;
}

class FunctionSchedule final : public GainSchedule {
 public:
  explicit FunctionSchedule(PositionGains (*f)(double)) : f_(f) {}
  PositionGains Evaluate(double m) const override { return f_(m); }
  std::unique_ptr<GainSchedule> Clone() const override {
    return std::make_unique<FunctionSchedule>(f_);
  }
  std::string description() const override { return "test function"; }

 private:
  PositionGains (*f_)(double);
};

LinearModelParameters Model() { return LinearModelParameters{}; }

TEST(AugmentedClosedLoopTest, PrintedEstimatorSignIsUnstableCorrectedIsStable) {
  for (double m : {0.1, 0.5, 1.0, 1.5}) {
    const PositionGains k = Table2Gains(m);
    const Eigen::Matrix3d printed = VerticalEstimatorMatrix(k, m, Model(), EstimatorSign::kPrinted);
    const Eigen::Matrix3d corrected =
        VerticalEstimatorMatrix(k, m, Model(), EstimatorSign::kCorrected);
    EXPECT_GT(SpectralAbscissa(printed), 0.0) << m;
    EXPECT_LT(SpectralAbscissa(corrected), 0.0) << m;
    // The printed sign flips a0 = c k_pz negative: a real root λ > 0 for any k_m > 0.
    const CubicCoefficients cp =
        VerticalEstimatorCharacteristicPolynomial(k, m, Model(), EstimatorSign::kPrinted);
    EXPECT_LT(cp.a0, 0.0);
    EXPECT_FALSE(AllConditionsPass(CubicHurwitzConditions(cp, "z-estimator")));
    EXPECT_TRUE(AllConditionsPass(CubicHurwitzConditions(
        VerticalEstimatorCharacteristicPolynomial(k, m, Model(), EstimatorSign::kCorrected),
        "z-estimator")));
  }
}

TEST(AugmentedClosedLoopTest, CubicMatchesEigenvalues) {
  std::mt19937 rng(31);
  for (int trial = 0; trial < 300; ++trial) {
    const PositionGains k = testing::RandomGains(&rng, -1.0, 6.0);
    const double m = 0.05 * (trial % 30);
    for (EstimatorSign sign : {EstimatorSign::kPrinted, EstimatorSign::kCorrected}) {
      const Eigen::VectorXd poly = testing::MonicPolynomialFromRoots(
          VerticalEstimatorMatrix(k, m, Model(), sign).eigenvalues());
      const CubicCoefficients c = VerticalEstimatorCharacteristicPolynomial(k, m, Model(), sign);
      EXPECT_NEAR(poly(1), c.a2, 1e-8);
      EXPECT_NEAR(poly(2), c.a1, 1e-8);
      EXPECT_NEAR(poly(3), c.a0, 1e-8);
      // The estimator loop's Hurwitz conditions agree with its eigenvalues.
      const double abscissa = SpectralAbscissa(VerticalEstimatorMatrix(k, m, Model(), sign));
      if (std::abs(abscissa) > 1e-7) {
        EXPECT_EQ(AllConditionsPass(CubicHurwitzConditions(c, "z")), abscissa < 0.0);
      }
    }
  }
}

// The 11×11 linearisation against finite differences of the nonlinear adaptive loop whose
// schedule has steep slopes: at the equilibrium the slopes multiply zero errors and drop out.
TEST(AugmentedClosedLoopTest, MatchesNonlinearAdaptiveLoopAndSlopesDropOut) {
  for (double mp : {0.3, 0.7, 1.2}) {
    ReferenceClosedLoop loop;
    loop.payload_mass = mp;
    loop.gains = SteepGains;
    loop.estimator_sign = 1.0;
    Vector11d x = Vector11d::Zero();
    x(10) = mp;
    ASSERT_LT(loop.Derivative(x).norm(), 1e-12);
    const Matrix11d a =
        AugmentedClosedLoopMatrix(SteepGains(mp), mp, Model(), EstimatorSign::kCorrected);
    const Matrix11d numeric = loop.Jacobian(x);
    EXPECT_LT((numeric - a).cwiseAbs().maxCoeff(), 1e-6 * (1.0 + a.cwiseAbs().maxCoeff()))
        << "numeric\n"
        << numeric << "\nanalytic\n"
        << a;

    // Away from the equilibrium (e_z ≠ 0) the m̂ column does carry −(dK_pz/dm) e_z: the slope
    // enters, but only multiplied by an error.
    Vector11d off = x;
    off(2) = 0.2;
    const double dkpz_dm = (SteepGains(mp + 1e-3).kpq(2) - SteepGains(mp - 1e-3).kpq(2)) / 2e-3;
    ASSERT_GT(std::abs(dkpz_dm), 1.0);
    const Matrix11d numeric_off = loop.Jacobian(off);
    // ∂(ṁ̂)/∂m̂ = k_m ∂u_qz/∂m̂ = −k_m (dK_pz/dm) e_z (k_m is constant in SteepGains).
    EXPECT_NEAR(numeric_off(10, 10), -SteepGains(mp).km * dkpz_dm * off(2), 1e-6);
  }
}

TEST(AugmentedClosedLoopTest, ThePrintedSignLinearisesToo) {
  ReferenceClosedLoop loop;
  loop.payload_mass = 0.5;
  loop.gains = Table2Gains;
  loop.estimator_sign = -1.0;
  Vector11d x = Vector11d::Zero();
  x(10) = 0.5;
  const Matrix11d a =
      AugmentedClosedLoopMatrix(Table2Gains(0.5), 0.5, Model(), EstimatorSign::kPrinted);
  EXPECT_LT((loop.Jacobian(x) - a).cwiseAbs().maxCoeff(), 1e-6 * (1.0 + a.cwiseAbs().maxCoeff()));
  EXPECT_GT(SpectralAbscissa(a), 0.0);
}

TEST(AugmentedClosedLoopTest, SpectrumIsSwingBlocksPlusEstimatorCubic) {
  std::mt19937 rng(8);
  for (int trial = 0; trial < 100; ++trial) {
    const PositionGains k = testing::RandomGains(&rng, 0.1, 6.0);
    const double m = 0.1 + 0.01 * trial;
    const Matrix11d a = AugmentedClosedLoopMatrix(k, m, Model(), EstimatorSign::kCorrected);
    Eigen::VectorXcd parts(11);
    parts << XBetaBlock(k, 1.0, 9.81).eigenvalues(), YAlphaBlock(k, 1.0, 9.81).eigenvalues(),
        VerticalEstimatorMatrix(k, m, Model(), EstimatorSign::kCorrected).eigenvalues();
    EXPECT_LT(EigenvalueSetDistance(a.eigenvalues(), parts), 1e-6);
  }
}

TEST(AugmentedClosedLoopTest, OnlyEquilibriumOfTheAdaptiveLoopIsTheTrueMass) {
  // With a wrong estimate, hover needs u_qz ≠ 0, so the estimator keeps moving: ṁ̂ ≠ 0.
  ReferenceClosedLoop loop;
  loop.payload_mass = 1.0;
  loop.gains = Table2Gains;
  for (double estimate : {0.0, 0.5, 1.5}) {
    const PositionGains k = Table2Gains(estimate);
    Vector11d x = Vector11d::Zero();
    x(10) = estimate;
    x(2) = MassErrorVerticalOffset(k, 1.0, estimate, Model());
    const Vector11d dx = loop.Derivative(x);
    EXPECT_LT(dx.head<10>().norm(), 1e-12) << "the offset hover balances the forces";
    // ṁ̂ = k_m u_qz = −k_m k_pz e_z*: towards the true mass.
    EXPECT_NEAR(dx(10), -k.km * k.kpq(2) * x(2), 1e-12);
    EXPECT_GT(dx(10) * (1.0 - estimate), 0.0);
  }
}

// A frozen wrong estimate: finite differences of the nonlinear loop about its offset hover.
TEST(AugmentedClosedLoopTest, MassErrorMatrixMatchesNonlinearLoop) {
  for (double mp : {0.5, 1.0}) {
    for (double estimate : {0.0, 0.2, 0.5, 0.9, 1.0, 1.4, 2.0}) {
      ReferenceClosedLoop loop;
      loop.payload_mass = mp;
      loop.gains = SteepGains;
      loop.estimate_is_state = false;
      const PositionGains k = SteepGains(estimate);
      Vector11d x = Vector11d::Zero();
      x(10) = estimate;
      x(2) = MassErrorVerticalOffset(k, mp, estimate, Model());
      ASSERT_LT(loop.Derivative(x).norm(), 1e-12);
      const Matrix10d numeric = loop.Jacobian(x).topLeftCorner<10, 10>();
      const Matrix10d a = MassErrorClosedLoopMatrix(k, mp, estimate, Model());
      EXPECT_LT((numeric - a).cwiseAbs().maxCoeff(), 1e-6 * (1.0 + a.cwiseAbs().maxCoeff()))
          << "m_p " << mp << " estimate " << estimate << "\nnumeric\n"
          << numeric << "\nanalytic\n"
          << a;
      // Blocks: the x–β block of the 10×10 is MassErrorSwingBlock.
      const int idx[4] = {0, 3, 7, 9};
      Eigen::Matrix4d xb;
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) xb(i, j) = a(idx[i], idx[j]);
      EXPECT_EQ((xb - MassErrorSwingBlock(XBetaGains(k), -1.0, mp, estimate, Model()))
                    .cwiseAbs()
                    .maxCoeff(),
                0.0);
    }
  }
}

TEST(AugmentedClosedLoopTest, MassErrorReducesToA2AtTheTrueMass) {
  const PositionGains k = Table2Gains(0.8);
  EXPECT_LT((MassErrorClosedLoopMatrix(k, 0.8, 0.8, Model()) - ClosedLoopMatrix(k, 1.0, 9.81))
                .cwiseAbs()
                .maxCoeff(),
            1e-15);
  EXPECT_EQ(MassErrorVerticalOffset(k, 0.8, 0.8, Model()), 0.0);
  const FunctionSchedule schedule(Table2Gains);
  const auto sweep = MassErrorSweep(schedule, 0.8, {0.0, 0.8, 1.6}, Model());
  ASSERT_EQ(sweep.size(), 3u);
  EXPECT_NEAR(sweep[1].abscissa_shift, 0.0, 1e-12);
  EXPECT_NEAR(sweep[1].swing_stiffness, 9.81, 1e-12);
  EXPECT_GT(sweep[0].swing_stiffness, 9.81);  // under-estimate: stiffer swing (a = gM/M̂)
  EXPECT_LT(sweep[2].swing_stiffness, 9.81);
  EXPECT_LT(sweep[0].vertical_offset, 0.0);  // under-estimate: the vehicle sags
  EXPECT_GT(sweep[2].vertical_offset, 0.0);
}

// The closed-form Hurwitz determinant of a swing block under a frozen wrong estimate, typed
// independently: Δ3 = w[(d + d_L)(d k_L − d_L k) + a' d d_L + d²(a' − w)], w = g/L,
// a' = g(m_q + m_p)/((m_q + m̂)L).
TEST(AugmentedClosedLoopTest, MassErrorHurwitzDeterminantClosedForm) {
  std::mt19937 rng(77);
  std::uniform_real_distribution<double> u(0.0, 2.0);
  for (int trial = 0; trial < 500; ++trial) {
    const SwingBlockGains g = XBetaGains(testing::RandomGains(&rng, -1.0, 6.0));
    const double mp = u(rng), estimate = u(rng);
    const LinearModelParameters model = Model();
    const QuarticCoefficients c = MassErrorSwingCharacteristicPolynomial(g, mp, estimate, model);
    const double w = model.gravity / model.cable_length;
    const double a = w * (model.quadrotor_mass + mp) / (model.quadrotor_mass + estimate);
    const double d = g.kd_position, k = g.kp_position, dl = g.kd_swing, kl = g.kp_swing;
    const double expected = w * ((d + dl) * (d * kl - dl * k) + a * d * dl + d * d * (a - w));
    const auto conditions = QuarticHurwitzConditions(c, "x-beta");
    EXPECT_NEAR(conditions[5].value, expected, 1e-9 * (1.0 + std::abs(expected)));
    EXPECT_NEAR(c.a1, w * d, 1e-12 * (1.0 + std::abs(w * d)));
    EXPECT_NEAR(c.a0, w * k, 1e-12 * (1.0 + std::abs(w * k)));
    // And the polynomial is that of the block.
    const Eigen::VectorXd poly = testing::MonicPolynomialFromRoots(
        MassErrorSwingBlock(g, -1.0, mp, estimate, model).eigenvalues());
    EXPECT_NEAR(poly(2), c.a2, 1e-8 * (1.0 + std::abs(c.a2)));
    EXPECT_NEAR(poly(4), c.a0, 1e-7 * (1.0 + std::abs(c.a0)));
  }
  // With a zero estimate Table 2 has no swing gains, yet the swing is damped when m_p > 0:
  // Δ3 = w d² (a' − w) > 0 because a' > w, through the tilt of the mismatched thrust.
  const LinearModelParameters model = Model();
  const SwingBlockGains zero = XBetaGains(Table2Gains(0.0));
  for (double mp : {0.1, 0.5, 1.0}) {
    EXPECT_TRUE(AllConditionsPass(QuarticHurwitzConditions(
        MassErrorSwingCharacteristicPolynomial(zero, mp, 0.0, model), "x-beta")));
    EXPECT_LT(SpectralAbscissa(MassErrorClosedLoopMatrix(Table2Gains(0.0), mp, 0.0, model)), 0.0);
  }
}

TEST(AugmentedClosedLoopTest, RejectsBadModel) {
  LinearModelParameters bad;
  bad.quadrotor_mass = 0.0;
  EXPECT_THROW(VerticalEstimatorMatrix(Table2Gains(1.0), 1.0, bad, EstimatorSign::kCorrected),
               std::invalid_argument);
  EXPECT_THROW(MassErrorClosedLoopMatrix(Table2Gains(1.0), -1.0, 1.0, Model()),
               std::invalid_argument);
}

}  // namespace
}  // namespace slung
