#include "stability/closed_loop_matrix.h"

#include <gtest/gtest.h>

#include <random>

#include "tests/stability/design_test_util.h"
#include "tests/stability/reference_closed_loop.h"

namespace slung {
namespace {

using testing::EigenvalueSetDistance;
using testing::RandomGains;
using testing::Table2Gains;

constexpr double kL = 1.0;
constexpr double kG = 9.81;

TEST(ClosedLoopMatrixTest, PrintedMatrixIsTheDerivedOneInFlippedSwingCoordinates) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const PositionGains k = RandomGains(&rng, -2.0, 10.0);
    const double l = 0.3 + 0.1 * (trial % 7);
    const Matrix10d a = ClosedLoopMatrix(k, l, kG);
    const Matrix10d printed = PrintedClosedLoopMatrix(k, l, kG);
    Eigen::Matrix<double, 10, 1> s;
    s << 1, 1, 1, 1, 1, 1, -1, -1, -1, -1;
    const Matrix10d sm = s.asDiagonal();
    // S = S⁻¹, so this is a similarity transform: identical eigenvalues.
    EXPECT_EQ((sm * a * sm - printed).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_LT(EigenvalueSetDistance(a.eigenvalues(), printed.eigenvalues()), 1e-7);
    // The two differ exactly in the signs of the coupling blocks (rows 3–5 × cols 6–9 and
    // rows 8–9 × cols 0–5), so the printed matrix is not A2 itself whenever gains couple.
    EXPECT_GT((a - printed).cwiseAbs().maxCoeff(), 0.0);
  }
}

TEST(ClosedLoopMatrixTest, DecouplesIntoXBetaYAlphaAndZBlocks) {
  std::mt19937 rng(12);
  // Permutation to (x, ẋ, β, β̇ | y, ẏ, α, α̇ | z, ż).
  const int order[10] = {0, 3, 7, 9, 1, 4, 6, 8, 2, 5};
  Eigen::Matrix<double, 10, 10> perm = Eigen::Matrix<double, 10, 10>::Zero();
  for (int i = 0; i < 10; ++i) perm(i, order[i]) = 1.0;
  for (int trial = 0; trial < 200; ++trial) {
    const PositionGains k = RandomGains(&rng, -2.0, 10.0);
    const Matrix10d a = ClosedLoopMatrix(k, kL, kG);
    Matrix10d expected = Matrix10d::Zero();
    expected.block<4, 4>(0, 0) = XBetaBlock(k, kL, kG);
    expected.block<4, 4>(4, 4) = YAlphaBlock(k, kL, kG);
    expected.block<2, 2>(8, 8) = VerticalBlock(k);
    EXPECT_EQ((perm * a * perm.transpose() - expected).cwiseAbs().maxCoeff(), 0.0);

    Eigen::VectorXcd blocks(10);
    blocks << XBetaBlock(k, kL, kG).eigenvalues(), YAlphaBlock(k, kL, kG).eigenvalues(),
        VerticalBlock(k).eigenvalues();
    EXPECT_LT(EigenvalueSetDistance(a.eigenvalues(), blocks), 1e-6);
  }
}

TEST(ClosedLoopMatrixTest, ClosedFormCharacteristicPolynomialsMatchEigenvalues) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int trial = 0; trial < 500; ++trial) {
    const PositionGains k = RandomGains(&rng, -2.0, 10.0);
    const double l = 0.5 + std::abs(u(rng));
    const auto check = [](const Eigen::Matrix4d& block, const QuarticCoefficients& c) {
      const Eigen::VectorXd poly = testing::MonicPolynomialFromRoots(block.eigenvalues());
      const double scale = 1.0 + block.cwiseAbs().maxCoeff();
      const double tol = 1e-9 * scale * scale * scale * scale;
      EXPECT_NEAR(poly(1), c.a3, tol);
      EXPECT_NEAR(poly(2), c.a2, tol);
      EXPECT_NEAR(poly(3), c.a1, tol);
      EXPECT_NEAR(poly(4), c.a0, tol);
    };
    check(XBetaBlock(k, l, kG), XBetaCharacteristicPolynomial(k, l, kG));
    check(YAlphaBlock(k, l, kG), YAlphaCharacteristicPolynomial(k, l, kG));
    // General swing stiffness and extra coupling (the mass-error model), both signs.
    const SwingBlockGains sg = XBetaGains(k);
    const double w = 2.0 + std::abs(u(rng)) * 5.0;
    const double s = u(rng) * 4.0;
    check(SwingBlock(sg, -1.0, l, w, s), SwingBlockCharacteristicPolynomial(sg, l, w, s));
    check(SwingBlock(sg, +1.0, l, w, s), SwingBlockCharacteristicPolynomial(sg, l, w, s));

    const Eigen::VectorXd zpoly = testing::MonicPolynomialFromRoots(VerticalBlock(k).eigenvalues());
    const QuadraticCoefficients zc = VerticalCharacteristicPolynomial(k);
    EXPECT_NEAR(zpoly(1), zc.a1, 1e-9 * (1.0 + std::abs(zc.a1)));
    EXPECT_NEAR(zpoly(2), zc.a0, 1e-9 * (1.0 + std::abs(zc.a0) + zc.a1 * zc.a1));
  }
}

// The derivation of A2 from (55)–(56) is checked against finite differences of an independent
// Newton–Euler closed loop (tests/stability/reference_closed_loop.h) with the true mass known.
TEST(ClosedLoopMatrixTest, MatchesLinearisationOfNonlinearClosedLoop) {
  std::mt19937 rng(14);
  for (int trial = 0; trial < 30; ++trial) {
    const PositionGains k =
        trial < 3 ? Table2Gains(0.5 * (trial + 1)) : RandomGains(&rng, 0.1, 8.0);
    testing::ReferenceClosedLoop loop;
    loop.payload_mass = trial < 3 ? 0.5 * (trial + 1) : 0.1 + 0.1 * (trial % 15);
    loop.cable_length = trial < 3 ? 1.0 : 0.4 + 0.05 * trial;
    loop.gains = [k](double) { return k; };
    loop.estimate_is_state = false;
    testing::Vector11d x = testing::Vector11d::Zero();
    x(10) = loop.payload_mass;
    ASSERT_LT(loop.Derivative(x).norm(), 1e-12) << "hover is an equilibrium";
    const Matrix10d numeric = loop.Jacobian(x).topLeftCorner<10, 10>();
    const Matrix10d a = ClosedLoopMatrix(k, loop.cable_length, loop.gravity);
    EXPECT_LT((numeric - a).cwiseAbs().maxCoeff(), 1e-6 * (1.0 + a.cwiseAbs().maxCoeff()))
        << "trial " << trial << "\nnumeric\n"
        << numeric << "\nA2\n"
        << a;
    // And it is not the printed matrix (whose coupling signs differ).
    EXPECT_GT((numeric - PrintedClosedLoopMatrix(k, loop.cable_length, loop.gravity))
                  .cwiseAbs()
                  .maxCoeff(),
              1e-3);
  }
}

// The proof of Theorem 2 calls A2 "negative definite"; it is Hurwitz but never negative
// definite: qᵀ A2 q = 0 for q = (e_p, 0, 0, 0), so A2 + A2ᵀ has a non-negative eigenvalue.
TEST(ClosedLoopMatrixTest, A2IsHurwitzButNotNegativeDefinite) {
  const Matrix10d a = ClosedLoopMatrix(Table2Gains(1.0), kL, kG);
  EXPECT_LT(SpectralAbscissa(a), 0.0);
  const Eigen::SelfAdjointEigenSolver<Matrix10d> sym(a + a.transpose());
  EXPECT_GE(sym.eigenvalues().maxCoeff(), 0.0);
}

TEST(ClosedLoopMatrixTest, SpectralAbscissaOfKnownMatrices) {
  Eigen::Matrix3d a;
  a << -1.0, 5.0, 0.0, -5.0, -1.0, 0.0, 0.0, 0.0, -0.25;  // −1 ± 5i, −0.25
  EXPECT_NEAR(SpectralAbscissa(a), -0.25, 1e-12);
  a(2, 2) = 0.5;
  EXPECT_NEAR(SpectralAbscissa(a), 0.5, 1e-12);
  EXPECT_THROW(SpectralAbscissa(Eigen::MatrixXd(2, 3)), std::invalid_argument);
}

TEST(ClosedLoopMatrixTest, RejectsNonPositiveCableLength) {
  const PositionGains k = Table2Gains(1.0);
  EXPECT_THROW(ClosedLoopMatrix(k, 0.0, kG), std::invalid_argument);
  EXPECT_THROW(XBetaBlock(k, -1.0, kG), std::invalid_argument);
}

}  // namespace
}  // namespace slung
