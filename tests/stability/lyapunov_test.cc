#include "stability/lyapunov.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "stability/closed_loop_matrix.h"
#include "tests/stability/reference_closed_loop.h"

namespace slung {
namespace {

// The reference: (I ⊗ Aᵀ + Aᵀ ⊗ I) vec(P) = −vec(Q), solved densely.
Eigen::MatrixXd KroneckerLyapunov(const Eigen::MatrixXd& a, const Eigen::MatrixXd& q) {
  const Eigen::Index n = a.rows();
  Eigen::MatrixXd op = Eigen::MatrixXd::Zero(n * n, n * n);
  const Eigen::MatrixXd at = a.transpose();
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      // Block (i, j) of I ⊗ Aᵀ is δ_ij Aᵀ; of Aᵀ ⊗ I it is (Aᵀ)_ij I.
      if (i == j) op.block(i * n, j * n, n, n) += at;
      op.block(i * n, j * n, n, n) += at(i, j) * Eigen::MatrixXd::Identity(n, n);
    }
  }
  const Eigen::VectorXd vq = Eigen::Map<const Eigen::VectorXd>(q.data(), n * n);
  const Eigen::VectorXd vp = op.fullPivLu().solve(-vq);
  return Eigen::Map<const Eigen::MatrixXd>(vp.data(), n, n);
}

// Random matrix shifted so its spectral abscissa is −margin.
Eigen::MatrixXd RandomStable(std::mt19937* rng, int n, double margin) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd a(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) a(i, j) = normal(*rng);
  const double abscissa = a.eigenvalues().real().maxCoeff();
  a -= (abscissa + margin) * Eigen::MatrixXd::Identity(n, n);
  return a;
}

int CountComplexSchurBlocks(const Eigen::MatrixXd& a) {
  const Eigen::RealSchur<Eigen::MatrixXd> schur(a);
  int count = 0;
  for (Eigen::Index k = 0; k + 1 < a.rows(); ++k) count += schur.matrixT()(k + 1, k) != 0.0;
  return count;
}

TEST(LyapunovTest, RandomStableTenByTenMatchesKronecker) {
  std::mt19937 rng(99);
  int complex_blocks = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::MatrixXd a = RandomStable(&rng, 10, 0.05 + 0.01 * (trial % 50));
    complex_blocks += CountComplexSchurBlocks(a);
    const Eigen::MatrixXd q = Eigen::MatrixXd::Identity(10, 10);
    const LyapunovSolution s = SolveContinuousLyapunov(a, q);
    ASSERT_TRUE(s.unique);
    EXPECT_LE(s.residual_norm, 1e-9) << trial;
    const Eigen::MatrixXd reference = KroneckerLyapunov(a, q);
    EXPECT_LT((s.p - reference).norm(), 1e-8 * (1.0 + reference.norm())) << trial;
    EXPECT_GT(s.min_eigenvalue, 0.0);  // A Hurwitz and Q > 0 ⇒ P > 0
    EXPECT_EQ((s.p - s.p.transpose()).norm(), 0.0);
    EXPECT_NEAR(s.max_eigenvalue, s.p.operatorNorm(), 1e-9 * s.max_eigenvalue);
  }
  EXPECT_GT(complex_blocks, 200) << "the 2×2 Schur-block path must be exercised";
}

TEST(LyapunovTest, GeneralSymmetricQAndSizes) {
  std::mt19937 rng(5);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int n = 1; n <= 12; ++n) {
    const Eigen::MatrixXd a = RandomStable(&rng, n, 0.3);
    Eigen::MatrixXd b(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) b(i, j) = normal(rng);
    const Eigen::MatrixXd q = b + b.transpose();  // symmetric, indefinite
    const LyapunovSolution s = SolveContinuousLyapunov(a, q);
    ASSERT_TRUE(s.unique);
    EXPECT_LE(s.residual_norm, 1e-9) << n;
    EXPECT_LT((s.p - KroneckerLyapunov(a, q)).norm(), 1e-8 * (1.0 + s.p.norm())) << n;
  }
}

TEST(LyapunovTest, TriangularAndPureRotationBlocks) {
  // Upper triangular (only 1×1 Schur blocks) and block-diagonal rotations (only 2×2 ones).
  Eigen::MatrixXd tri = Eigen::MatrixXd::Zero(5, 5);
  for (int i = 0; i < 5; ++i) {
    tri(i, i) = -1.0 - i;
    for (int j = i + 1; j < 5; ++j) tri(i, j) = 0.5 * (j - i);
  }
  Eigen::MatrixXd rot = Eigen::MatrixXd::Zero(6, 6);
  for (int k = 0; k < 3; ++k) {
    rot.block<2, 2>(2 * k, 2 * k) << -0.2 * (k + 1), 3.0 + k, -(3.0 + k), -0.2 * (k + 1);
    if (k < 2) rot(2 * k, 2 * k + 2) = 1.0;
  }
  for (const Eigen::MatrixXd* a : {&tri, &rot}) {
    const Eigen::MatrixXd q = Eigen::MatrixXd::Identity(a->rows(), a->rows());
    const LyapunovSolution s = SolveContinuousLyapunov(*a, q);
    ASSERT_TRUE(s.unique);
    EXPECT_LE(s.residual_norm, 1e-9);
    EXPECT_LT((s.p - KroneckerLyapunov(*a, q)).norm(), 1e-9 * (1.0 + s.p.norm()));
  }
  EXPECT_EQ(CountComplexSchurBlocks(rot), 3);
}

TEST(LyapunovTest, ClosedLoopA2OfTable2) {
  for (double m : {0.1, 0.5, 1.0, 1.5}) {
    const Matrix10d a = ClosedLoopMatrix(testing::Table2Gains(m), 1.0, 9.81);
    const LyapunovSolution s = SolveContinuousLyapunov(a);
    ASSERT_TRUE(s.unique) << m;
    EXPECT_LE(s.residual_norm, 1e-9) << m;
    const Eigen::MatrixXd q = Eigen::MatrixXd::Identity(10, 10);
    const Eigen::MatrixXd reference = KroneckerLyapunov(a, q);
    EXPECT_LT((s.p - reference).norm(), 1e-9 * reference.norm()) << m;
    EXPECT_GT(s.min_eigenvalue, 0.0) << m;
  }
}

// Inertia: with Q > 0, P has as many negative eigenvalues as A has unstable ones.
TEST(LyapunovTest, UnstableMatrixGivesIndefiniteP) {
  std::mt19937 rng(3);
  Eigen::MatrixXd a = RandomStable(&rng, 6, 0.5);
  a(0, 0) += 20.0;
  ASSERT_GT(a.eigenvalues().real().maxCoeff(), 0.0);
  const LyapunovSolution s = SolveContinuousLyapunov(a);
  ASSERT_TRUE(s.unique);
  EXPECT_LE(s.residual_norm, 1e-9);
  EXPECT_LT(s.min_eigenvalue, 0.0);
}

TEST(LyapunovTest, UndampedModeHasNoUniqueSolution) {
  // Table 2 at m_p = 0: K_pL = K_dL = 0 leaves the swing at ±i√(g/L).
  const Matrix10d a = ClosedLoopMatrix(testing::Table2Gains(0.0), 1.0, 9.81);
  const LyapunovSolution s = SolveContinuousLyapunov(a);
  EXPECT_FALSE(s.unique);
  EXPECT_TRUE(std::isnan(s.min_eigenvalue));
  Eigen::Matrix2d eigenvalue_zero;
  eigenvalue_zero << 0.0, 1.0, 0.0, -1.0;  // λ = 0: λ + λ = 0
  EXPECT_FALSE(SolveContinuousLyapunov(eigenvalue_zero).unique);
}

TEST(LyapunovTest, RejectsBadShapes) {
  EXPECT_THROW(SolveContinuousLyapunov(Eigen::MatrixXd::Identity(2, 3)), std::invalid_argument);
  EXPECT_THROW(
      SolveContinuousLyapunov(-Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Identity(3, 3)),
      std::invalid_argument);
  Eigen::Matrix2d q;
  q << 1.0, 2.0, 0.0, 1.0;
  EXPECT_THROW(SolveContinuousLyapunov(-Eigen::MatrixXd::Identity(2, 2), q), std::invalid_argument);
}

}  // namespace
}  // namespace slung
