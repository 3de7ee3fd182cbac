// Lyapunov functions for a moving parameter: a common P over a mass interval, checked
// independently on a grid 10× finer than the verify default, and a family that is stable for
// every frozen parameter but diverges under fast switching, which must be refused.
#include "stability/parameter_lyapunov.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <string>

#include "config/gain_schedule_yaml.h"
#include "slung_source_paths.h"
#include "stability/closed_loop_matrix.h"
#include "stability/lmi_solver.h"
#include "systems/controllers/paper_gain_schedule.h"

namespace slung {
namespace {

const std::string kSchedules = std::string(SLUNG_SOURCE_DIR) + "/examples/schedules/";

double MaxEigenvalue(const Eigen::MatrixXd& m) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (m + m.transpose()))
      .eigenvalues()
      .maxCoeff();
}

TEST(LmiSolverTest, SolvesASmallSdpAndDetectsInfeasibility) {
  // min t s.t. t − x ≥ 0, x − 2 ≥ 0 (1×1 blocks): t = 2.
  LmiProblem p;
  p.block_sizes = {1, 1};
  p.cost = Eigen::Vector2d(0.0, 1.0);  // variables (x, t)
  p.constant = {Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Constant(1, 1, 2.0)};
  p.coefficients = {{Eigen::MatrixXd::Constant(1, 1, -1.0), Eigen::MatrixXd::Constant(1, 1, 1.0)},
                    {Eigen::MatrixXd::Constant(1, 1, 1.0), Eigen::MatrixXd::Zero(1, 1)}};
  const LmiSolution s = SolveLmi(p);
  ASSERT_TRUE(s.solved()) << s.message;
  EXPECT_NEAR(s.y(1), 2.0, 1e-6);
  // x − 2 ≥ 0 and 1 − x ≥ 0 cannot both hold (t ≥ 0 is a harmless third block).
  p.block_sizes = {1, 1, 1};
  p.constant = {Eigen::MatrixXd::Constant(1, 1, 2.0), Eigen::MatrixXd::Constant(1, 1, -1.0),
                Eigen::MatrixXd::Zero(1, 1)};
  p.coefficients = {{Eigen::MatrixXd::Constant(1, 1, 1.0), Eigen::MatrixXd::Constant(1, 1, -1.0),
                     Eigen::MatrixXd::Zero(1, 1)},
                    {Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Zero(1, 1),
                     Eigen::MatrixXd::Constant(1, 1, 1.0)}};
  const LmiSolution t = SolveLmi(p);
  EXPECT_TRUE(t.infeasible()) << t.message;
  EXPECT_FALSE(t.solved()) << t.message;
}

// The certificate's P, checked on masses 10× denser than the default 0.05 kg grid (and at the
// knots): Aᵀ P + P A + 2σP < 0 from eigenvalues computed here, with A2 built from the schedule
// as flown (Evaluate), not from the certificate's vertex matrices.
void ExpectCommonLyapunovOnFineGrid(const GainSchedule& schedule, double lo, double hi,
                                    double sigma) {
  const MovingEstimateCertificate cert = CertifyMovingEstimate(schedule, lo, hi, sigma);
  ASSERT_TRUE(cert.common_pass) << FormatMovingEstimateText(cert);
  ASSERT_EQ(cert.p_common.rows(), 10);
  const Eigen::MatrixXd& p = cert.p_common;
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(p).eigenvalues().minCoeff(), 0.0);
  const int n = static_cast<int>(std::round((hi - lo) / 0.005));
  double worst = -INFINITY;
  for (int i = 0; i <= n; ++i) {
    const double m = lo + (hi - lo) * i / n;
    const Eigen::MatrixXd a = ClosedLoopMatrix(schedule.Evaluate(m), 1.0, 9.81);
    worst = std::max(worst, MaxEigenvalue(a.transpose() * p + p * a + 2.0 * sigma * p));
  }
  EXPECT_LT(worst, 0.0) << schedule.description();
}

// Table 2 over 0.05–1.5 kg: every frozen mass is stable, but no single P serves all of them
// (the SDP is infeasible); an affine P(m) does, for |dm̂/dt| up to a certified rate. Checked
// here on the x–β block over a 0.005 kg grid at both signs of dm̂/dt.
TEST(ParameterLyapunovTest, Table2NeedsARateBoundAwayFromZeroMass) {
  const double lo = 0.05, hi = 1.5;
  const MovingEstimateCertificate cert = CertifyMovingEstimate(PaperGainSchedule(), lo, hi, 0.0);
  EXPECT_FALSE(cert.common_pass);
  EXPECT_TRUE(cert.common[2].verified);
  ASSERT_TRUE(cert.rate_bounds[0].lyapunov.verified);
  const double rate = cert.rate_bounds[0].rate;
  EXPECT_GT(rate, 0.0);
  EXPECT_EQ(cert.certified_rate, std::min(rate, cert.rate_bounds[1].rate));
  const Eigen::MatrixXd p0 = cert.rate_bounds[0].lyapunov.p0, p1 = cert.rate_bounds[0].lyapunov.p1;
  const PaperGainSchedule paper;
  for (int i = 0; i <= 290; ++i) {
    const double m = lo + (hi - lo) * i / 290.0;
    const Eigen::MatrixXd p = p0 + ((m - lo) / (hi - lo)) * p1;
    const Eigen::Matrix4d a = XBetaBlock(paper.Evaluate(m), 1.0, 9.81);
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(p).eigenvalues().minCoeff(), 0.0);
    for (double sign : {-1.0, 1.0}) {
      const Eigen::MatrixXd v = a.transpose() * p + p * a + sign * rate / (hi - lo) * p1;
      EXPECT_LT(MaxEigenvalue(v), 0.0) << m;
    }
  }
}

TEST(ParameterLyapunovTest, DesignedScheduleHasACommonLyapunovMatrix) {
  ExpectCommonLyapunovOnFineGrid(*LoadGainSchedule(kSchedules + "designed.yaml"), 0.0, 1.5, 0.0);
}

TEST(ParameterLyapunovTest, Table2FromZeroHasNone) {
  // A2(0) has an undamped swing (λ = ±i√(g/L)): no P with AᵀP + PA < 0 exists at that vertex.
  const MovingEstimateCertificate cert = CertifyMovingEstimate(PaperGainSchedule(), 0.0, 1.5, 0.0);
  EXPECT_FALSE(cert.common_pass);
  EXPECT_TRUE(cert.common[2].verified);  // the z block does not depend on the mass
  EXPECT_FALSE(cert.common[0].verified);
}

// ẋ = A(s)x, A(s) = (1 − s)A1 + sA2: eigenvalues −0.1 ± i√((1 + s)(2 − s)) for every frozen s,
// but switching s by quadrant (A2 in the first and third, A1 in the second and fourth) pumps
// energy in and diverges.
const Eigen::Matrix2d kA1 = (Eigen::Matrix2d() << -0.1, 1.0, -2.0, -0.1).finished();
const Eigen::Matrix2d kA2 = (Eigen::Matrix2d() << -0.1, 2.0, -1.0, -0.1).finished();

std::vector<MatrixPiece> SwitchingFamily() {
  MatrixPiece piece;
  piece.param_lo = 0.0;
  piece.param_hi = 1.0;
  piece.bernstein = {IntervalMatrix(kA1), IntervalMatrix(kA2)};
  return {piece};
}

TEST(ParameterLyapunovTest, FastVariationThatDivergesIsRefused) {
  for (int i = 0; i <= 100; ++i) {
    const double s = i / 100.0;
    EXPECT_LT(SpectralAbscissa((1 - s) * kA1 + s * kA2), 0.0) << s;  // frozen: stable
  }
  const ParameterLyapunovResult common = FindParameterLyapunov(SwitchingFamily(), {});
  EXPECT_FALSE(common.verified) << common.message;
  // The simulation: RK4 with the quadrant switching law, 30 s.
  auto f = [](const Eigen::Vector2d& x) -> Eigen::Vector2d {
    return (x(0) * x(1) > 0.0 ? kA2 : kA1) * x;
  };
  Eigen::Vector2d x(1.0, 0.0);
  const double h = 1e-3;
  for (int k = 0; k < 30000; ++k) {
    const Eigen::Vector2d k1 = f(x), k2 = f(x + 0.5 * h * k1), k3 = f(x + 0.5 * h * k2),
                          k4 = f(x + h * k3);
    x += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  EXPECT_GT(x.norm(), 100.0);
}

TEST(ParameterLyapunovTest, RateBoundedLyapunovHoldsOnAFineGrid) {
  // The switching family admits a P(s) for slow enough variation; check what is certified.
  const RateBound bound = LargestCertifiedRate(SwitchingFamily(), 0.0);
  ASSERT_TRUE(bound.lyapunov.verified) << bound.lyapunov.message;
  EXPECT_GT(bound.rate, 0.0);
  EXPECT_LT(bound.rate, 1e3);
  const Eigen::MatrixXd p0 = bound.lyapunov.p0, p1 = bound.lyapunov.p1;
  for (int i = 0; i <= 1000; ++i) {
    const double s = i / 1000.0;
    const Eigen::Matrix2d a = (1 - s) * kA1 + s * kA2;
    const Eigen::MatrixXd p = p0 + s * p1;
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(p).eigenvalues().minCoeff(), 0.0);
    for (double sign : {-1.0, 1.0}) {
      EXPECT_LT(MaxEigenvalue(a.transpose() * p + p * a + sign * bound.rate * p1), 0.0) << s;
    }
  }
  // At four times the certified rate, the search fails.
  const ParameterLyapunovResult faster =
      FindParameterLyapunov(SwitchingFamily(), {0.0, true, 4.0 * bound.rate});
  EXPECT_FALSE(faster.verified);
}

TEST(ParameterLyapunovTest, BadOptionsThrow) {
  EXPECT_THROW(CertifyMovingEstimate(PaperGainSchedule(), 1.0, 0.5, 0.0), std::invalid_argument);
  EXPECT_THROW(CertifyMovingEstimate(PaperGainSchedule(), 0.0, 1.0, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace slung
