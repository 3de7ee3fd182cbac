#include "stability/lyapunov.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>
#include <vector>

namespace slung {
namespace {

struct DiagonalBlock {
  Eigen::Index start = 0;
  Eigen::Index size = 1;
  std::complex<double> eigenvalues[2];
};

// The 1×1 and 2×2 diagonal blocks of a real Schur form. Eigen splits 2×2 blocks with real
// eigenvalues and sets the subdiagonal of deflated positions to exactly zero, so a nonzero
// subdiagonal marks a complex-conjugate pair.
std::vector<DiagonalBlock> SchurBlocks(const Eigen::MatrixXd& t) {
  std::vector<DiagonalBlock> blocks;
  const Eigen::Index n = t.rows();
  for (Eigen::Index k = 0; k < n;) {
    DiagonalBlock b;
    b.start = k;
    if (k + 1 < n && t(k + 1, k) != 0.0) {
      b.size = 2;
      const double a = t(k, k), bb = t(k, k + 1), c = t(k + 1, k), d = t(k + 1, k + 1);
      const std::complex<double> mean = 0.5 * (a + d);
      const std::complex<double> root =
          std::sqrt(std::complex<double>(0.25 * (a - d) * (a - d) + bb * c));
      b.eigenvalues[0] = mean + root;
      b.eigenvalues[1] = mean - root;
    } else {
      b.size = 1;
      b.eigenvalues[0] = t(k, k);
    }
    blocks.push_back(b);
    k += b.size;
  }
  return blocks;
}

// min |λ_a + λ_b| over the eigenvalues of two diagonal blocks: the smallest eigenvalue of the
// small Sylvester operator Y ↦ T_iiᵀ Y + Y T_jj.
double Separation(const DiagonalBlock& i, const DiagonalBlock& j) {
  double s = std::numeric_limits<double>::infinity();
  for (int a = 0; a < i.size; ++a) {
    for (int b = 0; b < j.size; ++b) s = std::min(s, std::abs(i.eigenvalues[a] + j.eigenvalues[b]));
  }
  return s;
}

LyapunovSolution NotUnique() {
  LyapunovSolution s;
  s.unique = false;
  s.min_eigenvalue = s.max_eigenvalue = s.residual_norm = std::numeric_limits<double>::quiet_NaN();
  return s;
}

}  // namespace

LyapunovSolution SolveContinuousLyapunov(const Eigen::MatrixXd& a, const Eigen::MatrixXd& q) {
  const Eigen::Index n = a.rows();
  if (n == 0 || a.cols() != n || q.rows() != n || q.cols() != n) {
    throw std::invalid_argument("SolveContinuousLyapunov: A and Q must be square and equal size");
  }
  if (!a.allFinite() || !q.allFinite()) {
    throw std::invalid_argument("SolveContinuousLyapunov: A and Q must be finite");
  }
  if ((q - q.transpose()).norm() > 1e-12 * std::max(1.0, q.norm())) {
    throw std::invalid_argument("SolveContinuousLyapunov: Q must be symmetric");
  }

  const Eigen::RealSchur<Eigen::MatrixXd> schur(a);
  if (schur.info() != Eigen::Success) return NotUnique();
  const Eigen::MatrixXd& t = schur.matrixT();
  const Eigen::MatrixXd& u = schur.matrixU();
  const std::vector<DiagonalBlock> blocks = SchurBlocks(t);
  // Sums of eigenvalues this close to zero (relative to ‖A‖) make the equation singular.
  const double tolerance = 1e-10 * std::max(a.norm(), std::numeric_limits<double>::min());

  const Eigen::MatrixXd c = -(u.transpose() * q * u);
  Eigen::MatrixXd x = Eigen::MatrixXd::Zero(n, n);
  using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 4, 4>;
  using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 4, 1>;
  // Block (i, j) of Tᵀ X + X T = C, with T block upper triangular:
  //   T_iiᵀ X_ij + X_ij T_jj = C_ij − Σ_{k<i} T_kiᵀ X_kj − Σ_{l<j} X_il T_lj.
  // Column blocks j in order and, within each, row blocks i in order, so every X on the right
  // is already known.
  for (const DiagonalBlock& bj : blocks) {
    const Eigen::Index sj = bj.start, nj = bj.size;
    for (const DiagonalBlock& bi : blocks) {
      const Eigen::Index si = bi.start, ni = bi.size;
      if (Separation(bi, bj) <= tolerance) return NotUnique();
      Small r = c.block(si, sj, ni, nj);
      if (si > 0) r.noalias() -= t.block(0, si, si, ni).transpose() * x.block(0, sj, si, nj);
      if (sj > 0) r.noalias() -= x.block(si, 0, ni, sj) * t.block(0, sj, sj, nj);
      // vec(T_iiᵀ Y + Y T_jj) = (I ⊗ T_iiᵀ + T_jjᵀ ⊗ I) vec(Y), column-major vec.
      const Eigen::Index m = ni * nj;
      Small op = Small::Zero(m, m);
      for (Eigen::Index col = 0; col < nj; ++col) {
        op.block(col * ni, col * ni, ni, ni) += t.block(si, si, ni, ni).transpose();
        for (Eigen::Index row = 0; row < nj; ++row) {
          op.block(row * ni, col * ni, ni, ni) += t(sj + col, sj + row) * Small::Identity(ni, ni);
        }
      }
      const SmallVector rhs = Eigen::Map<const SmallVector>(r.data(), m);
      const SmallVector y = op.fullPivLu().solve(rhs);
      x.block(si, sj, ni, nj) = Eigen::Map<const Small>(y.data(), ni, nj);
    }
  }

  LyapunovSolution s;
  s.unique = true;
  s.p = u * x * u.transpose();
  s.p = 0.5 * (s.p + s.p.transpose()).eval();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(s.p, Eigen::EigenvaluesOnly);
  s.min_eigenvalue = eig.eigenvalues()(0);
  s.max_eigenvalue = eig.eigenvalues()(n - 1);
  s.residual_norm = (a.transpose() * s.p + s.p * a + q).norm();
  return s;
}

LyapunovSolution SolveContinuousLyapunov(const Eigen::MatrixXd& a) {
  return SolveContinuousLyapunov(a, Eigen::MatrixXd::Identity(a.rows(), a.cols()));
}

}  // namespace slung
