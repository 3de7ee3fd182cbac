#pragma once

#include <Eigen/Dense>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "stability/interval.h"
#include "systems/controllers/gain_schedule.h"

namespace slung {

/// A square matrix of Intervals (row-major), an enclosure of a set of real matrices.
struct IntervalMatrix {
  int n = 0;
  std::vector<Interval> e;
  explicit IntervalMatrix(int size = 0) : n(size), e(static_cast<size_t>(size) * size) {}
  explicit IntervalMatrix(const Eigen::MatrixXd& m);
  Interval& operator()(int i, int j) { return e[static_cast<size_t>(i) * n + j]; }
  const Interval& operator()(int i, int j) const { return e[static_cast<size_t>(i) * n + j]; }
  Eigen::MatrixXd Mid() const;
};

/// One polynomial piece of a matrix family A(s), s ∈ [0, 1], in Bernstein form:
/// A(s) = Σ_j A_j C(d, j) s^j (1 − s)^(d−j). The family parameter runs over
/// [param_lo, param_hi] on this piece (e.g. payload mass, kg) as s goes 0 → 1.
struct MatrixPiece {
  double param_lo = 0.0;
  double param_hi = 0.0;
  std::vector<IntervalMatrix> bernstein;  ///< A_0 … A_d (enclosures)
};

/// Settings of the Lyapunov search.
struct ParameterLyapunovOptions {
  double decay = 0.0;  ///< σ ≥ 0: V̇ ≤ −2σV is required (rate σ of decay of √V), 1/s
  /// Affine P(p) = P0 + ((p − p_lo)/(p_hi − p_lo)) P1 with |dp/dt| ≤ rate (else P constant).
  bool parameter_dependent = false;
  double rate = 0.0;  ///< bound on |dp/dt| (parameter units per second)
};

/// A Lyapunov function V = xᵀ P(p) x for ẋ = A(p(t)) x.
struct ParameterLyapunovResult {
  bool solved = false;    ///< the SDP returned a candidate
  bool verified = false;  ///< the candidate passed the sound check
  std::string message;
  Eigen::MatrixXd p0;  ///< P at the low end of the parameter range
  Eigen::MatrixXd p1;  ///< P(p_hi) − P(p_lo) (zero for a common P)
  /// A proven lower bound of min over the family of λ_min(−(AᵀP + PA + 2σP ± rate·dP/dp)),
  /// normalised by λ_max(P) (so ≥ 0 means V̇ ≤ −2σV; > 0 strictly); NaN when not solved.
  double certified_margin = 0.0;
  double condition = 0.0;  ///< the SDP's t: I ⪯ P ⪯ t I
};

/// Searches V = xᵀP(p)x with P ⪰ I, P ⪯ tI (t minimised) and, on every piece and every
/// Bernstein coefficient of the (matrix polynomial) AᵀP + PA + 2σP ± rate·dP/dp, ⪯ −I — which
/// implies the inequality at every p of the pieces and every |dp/dt| ≤ rate, because the family
/// is a convex combination of those coefficients. Solved with CSDP, then checked soundly: the
/// coefficient matrices are recomputed in Interval arithmetic from the enclosures, and each is
/// shown negative definite by λ_max(mid) + ‖radius‖_F + rounding allowance < 0.
ParameterLyapunovResult FindParameterLyapunov(const std::vector<MatrixPiece>& pieces,
                                              const ParameterLyapunovOptions& options);

/// The largest rate for which an affine P(p) is found and verified (bisection, relative
/// tolerance 1e-3, up to `max_rate`); 0 and an unsolved result when none exists even at rate 0.
struct RateBound {
  double rate = 0.0;
  ParameterLyapunovResult lyapunov;
};
RateBound LargestCertifiedRate(const std::vector<MatrixPiece>& pieces, double decay,
                               double max_rate = 1e3);

/// The blocks of A2 (x–β, y–α: 4×4; z: 2×2) of `schedule` over [mass_min, mass_max] as matrix
/// pieces: on each polynomial piece of the schedule the gains' Bernstein coefficients give
/// gain vectors whose convex hull holds the gains, and A2 is affine in the gains.
std::vector<std::vector<MatrixPiece>> A2BlockPieces(const GainSchedule& schedule, double mass_min,
                                                    double mass_max, double cable_length,
                                                    double gravity);

/// The moving-estimate certificate of `slung verify --moving-estimate`.
struct MovingEstimateCertificate {
  double mass_min = 0.0, mass_max = 0.0, margin = 0.0;
  /// Per block (x-beta, y-alpha, z): the common P, and when it does not exist the affine
  /// P(m) with the largest certified |dm̂/dt|.
  std::vector<std::string> block_names;
  std::vector<ParameterLyapunovResult> common;
  std::vector<RateBound> rate_bounds;  ///< filled for blocks without a common P
  int vertices = 0;                    ///< Bernstein vertex matrices per block
  bool common_pass = false;            ///< a verified common P for every block
  /// min over blocks of the certified rate (∞ when every block has a common P), kg/s.
  double certified_rate = 0.0;
  /// P of the whole A2 on its state (e_p, ė_p, γ, γ̇), assembled from the blocks' P0.
  Eigen::MatrixXd p_common;
};

/// Runs FindParameterLyapunov (common P) per block, and LargestCertifiedRate where that fails.
/// Throws std::invalid_argument for bad options or an unsupported schedule type.
MovingEstimateCertificate CertifyMovingEstimate(const GainSchedule& schedule, double mass_min,
                                                double mass_max, double margin,
                                                double cable_length = 1.0, double gravity = 9.81);

std::string FormatMovingEstimateText(const MovingEstimateCertificate& certificate);
nlohmann::json MovingEstimateToJson(const MovingEstimateCertificate& certificate);

}  // namespace slung
