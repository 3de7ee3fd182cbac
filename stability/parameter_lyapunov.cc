#include "stability/parameter_lyapunov.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "common/string_format.h"
#include "stability/continuum_certificate.h"
#include "stability/interval_polynomial.h"
#include "stability/lmi_solver.h"

namespace slung {

IntervalMatrix::IntervalMatrix(const Eigen::MatrixXd& m)
    : IntervalMatrix(static_cast<int>(m.rows())) {
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) (*this)(i, j) = Interval(m(i, j));
  }
}

Eigen::MatrixXd IntervalMatrix::Mid() const {
  Eigen::MatrixXd m(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) m(i, j) = (*this)(i, j).Mid();
  }
  return m;
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

IntervalMatrix Add(const IntervalMatrix& a, const IntervalMatrix& b, Interval scale_b) {
  IntervalMatrix c(a.n);
  for (size_t k = 0; k < a.e.size(); ++k) c.e[k] = a.e[k] + scale_b * b.e[k];
  return c;
}

// Aᵀ P + P A for a symmetric P.
IntervalMatrix LyapunovTerm(const IntervalMatrix& a, const IntervalMatrix& p) {
  const int n = a.n;
  IntervalMatrix c(n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      Interval s(0.0);
      for (int k = 0; k < n; ++k) s = s + a(k, i) * p(k, j) + p(i, k) * a(k, j);
      c(i, j) = s;
    }
  }
  return c;
}

double Binomial(int n, int k) {
  double b = 1.0;
  for (int i = 1; i <= k; ++i) b = b * (n - k + i) / i;
  return b;
}

// The symmetric basis matrix of upper-triangular variable `index` of an n×n P.
Eigen::MatrixXd Basis(int n, int index) {
  Eigen::MatrixXd e = Eigen::MatrixXd::Zero(n, n);
  int k = 0;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i <= j; ++i, ++k) {
      if (k == index) {
        e(i, j) = e(j, i) = 1.0;
        return e;
      }
    }
  }
  return e;
}

Eigen::MatrixXd FromVariables(int n, const Eigen::VectorXd& y, int offset) {
  Eigen::MatrixXd p(n, n);
  int k = offset;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i <= j; ++i, ++k) p(i, j) = p(j, i) = y(k);
  }
  return p;
}

struct Range {
  double lo, hi;
};

Range ParameterRange(const std::vector<MatrixPiece>& pieces) {
  return {pieces.front().param_lo, pieces.back().param_hi};
}

// Every matrix that must be ⪯ −I (negative definite after normalisation): the Bernstein
// coefficients, on each piece, of AᵀP + PA + 2σP + sign·rate·dP/dp with P(s) = P_u(1 − s) + P_v s.
std::vector<IntervalMatrix> DerivativeCoefficients(const std::vector<MatrixPiece>& pieces,
                                                   const IntervalMatrix& p0,
                                                   const IntervalMatrix& p1,
                                                   const ParameterLyapunovOptions& o) {
  const Range r = ParameterRange(pieces);
  const double width = r.hi - r.lo;
  const bool dependent = o.parameter_dependent && width > 0.0;
  std::vector<IntervalMatrix> out;
  for (const MatrixPiece& piece : pieces) {
    const int d = static_cast<int>(piece.bernstein.size()) - 1;
    IntervalMatrix pu = p0, pv = p0;
    if (dependent) {
      pu = Add(p0, p1, (Interval(piece.param_lo) - Interval(r.lo)) / Interval(width));
      pv = Add(p0, p1, (Interval(piece.param_hi) - Interval(r.lo)) / Interval(width));
    }
    const IntervalMatrix ends[2] = {pu, pv};
    std::vector<IntervalMatrix> q;
    for (int l = 0; l <= d + 1; ++l) {
      IntervalMatrix c(pu.n);
      for (int k = 0; k <= 1; ++k) {
        const int j = l - k;
        if (j < 0 || j > d) continue;
        const Interval w = Interval::Quotient(Binomial(d, j) * Binomial(1, k), Binomial(d + 1, l));
        c = Add(c, LyapunovTerm(piece.bernstein[j], ends[k]), w);
      }
      // 2σ P(s), degree-elevated to d + 1.
      const Interval t = Interval::Quotient(l, d + 1);
      c = Add(c, pu, Interval(2.0 * o.decay) * (Interval(1.0) - t));
      c = Add(c, pv, Interval(2.0 * o.decay) * t);
      q.push_back(c);
    }
    if (!dependent || o.rate == 0.0) {
      for (auto& c : q) out.push_back(std::move(c));
      continue;
    }
    const Interval rate_term = Interval(o.rate) / Interval(width);
    for (double sign : {-1.0, 1.0}) {
      for (const IntervalMatrix& c : q) out.push_back(Add(c, p1, Interval(sign) * rate_term));
    }
  }
  return out;
}

// P at every piece end (each must be ⪰ I, and ⪯ tI).
std::vector<IntervalMatrix> EndValues(const std::vector<MatrixPiece>& pieces,
                                      const IntervalMatrix& p0, const IntervalMatrix& p1,
                                      const ParameterLyapunovOptions& o) {
  const Range r = ParameterRange(pieces);
  const double width = r.hi - r.lo;
  if (!(o.parameter_dependent && width > 0.0)) return {p0};
  std::vector<IntervalMatrix> out;
  out.push_back(p0);
  for (const MatrixPiece& piece : pieces) {
    out.push_back(Add(p0, p1, (Interval(piece.param_hi) - Interval(r.lo)) / Interval(width)));
  }
  return out;
}

// A proven lower bound of λ_min over the matrices the interval matrix encloses: Weyl with the
// radius (‖R‖₂ ≤ ‖R‖_F) and an allowance for the symmetric eigensolver's backward error.
double CertifiedMinEigenvalue(const IntervalMatrix& m) {
  const int n = m.n;
  Eigen::MatrixXd mid(n, n), rad(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const Interval x = m(i, j);
      if (!std::isfinite(x.lo) || !std::isfinite(x.hi)) return -kInf;
      mid(i, j) = x.Mid();
      rad(i, j) = std::max(x.hi - mid(i, j), mid(i, j) - x.lo);
    }
  }
  const Eigen::MatrixXd sym = 0.5 * (mid + mid.transpose());
  const double asym = 0.5 * (mid - mid.transpose()).norm();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(sym, Eigen::EigenvaluesOnly);
  const double eps = std::numeric_limits<double>::epsilon();
  return eig.eigenvalues().minCoeff() - rad.norm() - asym - 16.0 * n * eps * sym.norm();
}

}  // namespace

ParameterLyapunovResult FindParameterLyapunov(const std::vector<MatrixPiece>& pieces,
                                              const ParameterLyapunovOptions& o) {
  if (pieces.empty() || pieces.front().bernstein.empty()) {
    throw std::invalid_argument("FindParameterLyapunov: no matrices");
  }
  if (!(o.decay >= 0.0) || !std::isfinite(o.decay) || !(o.rate >= 0.0) || !std::isfinite(o.rate)) {
    throw std::invalid_argument("FindParameterLyapunov: decay and rate must be >= 0 and finite");
  }
  const int n = pieces.front().bernstein.front().n;
  const int nv = n * (n + 1) / 2;
  const Range r = ParameterRange(pieces);
  const bool dependent = o.parameter_dependent && r.hi > r.lo;
  const int k = nv * (dependent ? 2 : 1) + 1;  // P0, [P1,] t
  const IntervalMatrix zero(Eigen::MatrixXd::Zero(n, n));

  // Each block of the SDP is linear in the variables: its coefficient matrices come from
  // evaluating the constraint matrices at unit variables.
  auto constraints_at = [&](int variable) {
    IntervalMatrix p0 = zero, p1 = zero;
    if (variable < nv)
      p0 = IntervalMatrix(Basis(n, variable));
    else if (variable < 2 * nv && dependent)
      p1 = IntervalMatrix(Basis(n, variable - nv));
    std::vector<Eigen::MatrixXd> blocks;
    for (const auto& c : DerivativeCoefficients(pieces, p0, p1, o)) blocks.push_back(-c.Mid());
    const auto ends = EndValues(pieces, p0, p1, o);
    for (const auto& e : ends) blocks.push_back(e.Mid());   // P ⪰ I
    for (const auto& e : ends) blocks.push_back(-e.Mid());  // t I − P ⪰ 0
    if (variable == k - 1) {
      for (size_t b = blocks.size() - ends.size(); b < blocks.size(); ++b) {
        blocks[b] = Eigen::MatrixXd::Identity(n, n);
      }
    }
    for (auto& b : blocks) b = 0.5 * (b + b.transpose());
    return blocks;
  };
  LmiProblem problem;
  problem.cost = Eigen::VectorXd::Zero(k);
  problem.cost(k - 1) = 1.0;
  for (int i = 0; i < k; ++i) problem.coefficients.push_back(constraints_at(i));
  const size_t nblocks = problem.coefficients.front().size();
  const size_t nends = EndValues(pieces, zero, zero, o).size();
  problem.block_sizes.assign(nblocks, n);
  for (size_t b = 0; b < nblocks; ++b) {
    problem.constant.push_back(b < nblocks - nends
                                   ? Eigen::MatrixXd(Eigen::MatrixXd::Identity(n, n))
                                   : Eigen::MatrixXd(Eigen::MatrixXd::Zero(n, n)));
  }
  const LmiSolution sol = SolveLmi(problem);

  ParameterLyapunovResult out;
  out.solved = sol.solved();
  out.message = sol.message;
  out.certified_margin = kNaN;
  if (!out.solved) return out;
  out.p0 = FromVariables(n, sol.y, 0);
  out.p1 = dependent ? FromVariables(n, sol.y, nv) : Eigen::MatrixXd::Zero(n, n);
  out.condition = sol.y(k - 1);
  // The sound check, from the enclosures and the P actually returned.
  const IntervalMatrix p0(out.p0), p1(out.p1);
  double margin = kInf, pmax = 0.0, pmin = kInf;
  for (const auto& c : DerivativeCoefficients(pieces, p0, p1, o)) {
    IntervalMatrix neg(c.n);
    for (size_t i = 0; i < c.e.size(); ++i) neg.e[i] = -c.e[i];
    margin = std::min(margin, CertifiedMinEigenvalue(neg));
  }
  for (const auto& e : EndValues(pieces, p0, p1, o)) {
    pmin = std::min(pmin, CertifiedMinEigenvalue(e));
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(e.Mid(), Eigen::EigenvaluesOnly);
    pmax = std::max(pmax, eig.eigenvalues().maxCoeff());
  }
  out.certified_margin = margin / pmax;
  out.verified = margin > 0.0 && pmin > 0.0;
  if (!out.verified) out.message += "; the candidate failed the sound check";
  return out;
}

RateBound LargestCertifiedRate(const std::vector<MatrixPiece>& pieces, double decay,
                               double max_rate) {
  ParameterLyapunovOptions o{decay, true, 0.0};
  RateBound best;
  best.lyapunov = FindParameterLyapunov(pieces, o);
  if (!best.lyapunov.verified) return best;
  double good = 0.0, bad = kInf;
  for (double rate = 1e-2; rate <= max_rate; rate *= 4.0) {
    o.rate = rate;
    ParameterLyapunovResult r = FindParameterLyapunov(pieces, o);
    if (!r.verified) {
      bad = rate;
      break;
    }
    good = rate;
    best = {rate, std::move(r)};
  }
  if (!std::isfinite(bad)) return best;
  while (bad - good > 1e-3 * bad) {
    o.rate = 0.5 * (good + bad);
    ParameterLyapunovResult r = FindParameterLyapunov(pieces, o);
    if (r.verified) {
      good = o.rate;
      best = {o.rate, std::move(r)};
    } else {
      bad = o.rate;
    }
  }
  return best;
}

std::vector<std::vector<MatrixPiece>> A2BlockPieces(const GainSchedule& schedule, double lo,
                                                    double hi, double cable_length,
                                                    double gravity) {
  std::vector<std::vector<MatrixPiece>> blocks(3);
  const Interval l(cable_length);
  const Interval w = Interval(gravity) / l;
  for (const auto& [u, v] : SchedulePieces(schedule, lo, hi)) {
    const std::vector<IntervalPolynomial> g = PieceGainPolynomials(schedule, u, v);
    int degree = 0;
    for (const auto& p : g) degree = std::max(degree, p.degree());
    // Bernstein coefficients of every gain at the common degree (padding with zero
    // coefficients raises the degree).
    std::vector<std::vector<Interval>> b;
    for (const auto& p : g) {
      std::vector<Interval> c = p.coefficients();
      c.resize(degree + 1, Interval(0.0));
      b.push_back(IntervalPolynomial(c).BernsteinCoefficients());
    }
    MatrixPiece pieces[3];
    for (auto& piece : pieces) piece.param_lo = u, piece.param_hi = v;
    for (int j = 0; j <= degree; ++j) {
      // Swing block (e, ė, θ, θ̇), sign −1 for x–β, +1 for y–α (closed_loop_matrix.h).
      auto swing = [&](int k, int d, int kl, int dl, double sign) {
        IntervalMatrix a(4);
        const Interval s(sign);
        a(0, 1) = 1.0;
        a(1, 0) = -b[k][j];
        a(1, 1) = -b[d][j];
        a(1, 2) = -(s * l * b[kl][j]);
        a(1, 3) = -(s * l * b[dl][j]);
        a(2, 3) = 1.0;
        a(3, 0) = -(s * b[k][j] / l);
        a(3, 1) = -(s * b[d][j] / l);
        a(3, 2) = -(b[kl][j] + w);
        a(3, 3) = -b[dl][j];
        return a;
      };
      pieces[0].bernstein.push_back(swing(0, 3, 7, 9, -1.0));
      pieces[1].bernstein.push_back(swing(1, 4, 6, 8, +1.0));
      IntervalMatrix z(2);
      z(0, 1) = 1.0;
      z(1, 0) = -b[2][j];
      z(1, 1) = -b[5][j];
      pieces[2].bernstein.push_back(z);
    }
    for (int i = 0; i < 3; ++i) blocks[i].push_back(pieces[i]);
  }
  return blocks;
}

MovingEstimateCertificate CertifyMovingEstimate(const GainSchedule& schedule, double lo, double hi,
                                                double margin, double cable_length,
                                                double gravity) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || lo < 0.0 || hi < lo) {
    throw std::invalid_argument("moving estimate: need 0 <= start <= end (kg)");
  }
  if (!(margin >= 0.0) || !std::isfinite(margin)) {
    throw std::invalid_argument("moving estimate: margin must be >= 0 and finite");
  }
  MovingEstimateCertificate cert;
  cert.mass_min = lo;
  cert.mass_max = hi;
  cert.margin = margin;
  cert.block_names = {"x-beta", "y-alpha", "z"};
  const auto blocks = A2BlockPieces(schedule, lo, hi, cable_length, gravity);
  cert.vertices = 0;
  for (const MatrixPiece& p : blocks[0]) cert.vertices += static_cast<int>(p.bernstein.size());
  cert.common_pass = true;
  cert.certified_rate = kInf;
  // State indices of each block in A2's (e_p, ė_p, γ, γ̇) = (x y z, ẋ ẏ ż, α β, α̇ β̇).
  const std::vector<std::vector<int>> index = {{0, 3, 7, 9}, {1, 4, 6, 8}, {2, 5}};
  cert.p_common = Eigen::MatrixXd::Zero(10, 10);
  for (size_t b = 0; b < blocks.size(); ++b) {
    cert.common.push_back(FindParameterLyapunov(blocks[b], {margin, false, 0.0}));
    const ParameterLyapunovResult& c = cert.common.back();
    if (c.verified) {
      for (size_t i = 0; i < index[b].size(); ++i) {
        for (size_t j = 0; j < index[b].size(); ++j) {
          cert.p_common(index[b][i], index[b][j]) = c.p0(i, j);
        }
      }
      cert.rate_bounds.emplace_back();
      cert.rate_bounds.back().rate = kInf;
      continue;
    }
    cert.common_pass = false;
    cert.rate_bounds.push_back(LargestCertifiedRate(blocks[b], margin));
    cert.certified_rate = std::min(cert.certified_rate, cert.rate_bounds.back().rate);
  }
  if (!cert.common_pass) cert.p_common.resize(0, 0);
  return cert;
}

std::string FormatMovingEstimateText(const MovingEstimateCertificate& c) {
  std::ostringstream out;
  out << "\nMoving estimate over m_hat in [" << StrFormat("%.6g", c.mass_min) << ", "
      << StrFormat("%.6g", c.mass_max) << "] kg, margin sigma = " << StrFormat("%.6g", c.margin)
      << " 1/s\n"
      << "  V = x^T P x with dV/dt <= -2 sigma V: a common P (A^T P + P A + 2 sigma P < 0 at the "
      << c.vertices << "\n"
      << "  Bernstein vertex matrices of each block; CSDP, then checked in interval arithmetic)\n"
      << "  holds however fast m_hat(t) moves; otherwise P(m) affine in m, with the largest\n"
      << "  certified |dm_hat/dt|\n";
  for (size_t b = 0; b < c.block_names.size(); ++b) {
    const ParameterLyapunovResult& k = c.common[b];
    out << StrFormat("  %-8s ", c.block_names[b].c_str());
    if (k.verified) {
      out << "common P found, condition number <= " << StrFormat("%.4g", k.condition)
          << ", extra decay " << StrFormat("%.3g", k.certified_margin) << " 1/s\n";
    } else {
      const RateBound& r = c.rate_bounds[b];
      out << "no common P (" << k.message << "); ";
      if (r.lyapunov.verified) {
        out << "P(m) certified for |dm_hat/dt| <= " << StrFormat("%.4g", r.rate) << " kg/s\n";
      } else {
        out << "no affine P(m) either\n";
      }
    }
  }
  out << "Moving estimate: "
      << (c.common_pass
              ? "PASS (any rate)"
              : (c.certified_rate > 0.0 ? "rate-limited: |dm_hat/dt| <= " +
                                              StrFormat("%.4g", c.certified_rate) + " kg/s"
                                        : std::string("FAIL")))
      << "\n";
  return out.str();
}

namespace {

nlohmann::json MatrixJson(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json ResultJson(const ParameterLyapunovResult& r) {
  nlohmann::json j = {{"solved", r.solved}, {"verified", r.verified}, {"message", r.message}};
  if (r.solved) {
    j["condition"] = r.condition;
    j["certified_margin"] = std::isfinite(r.certified_margin) ? nlohmann::json(r.certified_margin)
                                                              : nlohmann::json(nullptr);
    j["p0"] = MatrixJson(r.p0);
    j["p1"] = MatrixJson(r.p1);
  }
  return j;
}

}  // namespace

nlohmann::json MovingEstimateToJson(const MovingEstimateCertificate& c) {
  nlohmann::json j;
  j["interval"] = {c.mass_min, c.mass_max};
  j["margin"] = c.margin;
  j["vertices_per_block"] = c.vertices;
  j["common_pass"] = c.common_pass;
  j["certified_rate"] =
      std::isfinite(c.certified_rate) ? nlohmann::json(c.certified_rate) : nlohmann::json(nullptr);
  j["rate_unbounded"] = !std::isfinite(c.certified_rate);
  nlohmann::json blocks = nlohmann::json::array();
  for (size_t b = 0; b < c.block_names.size(); ++b) {
    nlohmann::json x = {{"name", c.block_names[b]}, {"common", ResultJson(c.common[b])}};
    if (!c.common[b].verified) {
      x["rate_bound"] = {{"rate", c.rate_bounds[b].rate},
                         {"lyapunov", ResultJson(c.rate_bounds[b].lyapunov)}};
    }
    blocks.push_back(x);
  }
  j["blocks"] = blocks;
  if (c.p_common.size() > 0) j["p"] = MatrixJson(c.p_common);
  return j;
}

}  // namespace slung
