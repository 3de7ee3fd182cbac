#include <gtest/gtest.h>

#include <cmath>

#include "config/design_config.h"
#include "config/gain_schedule_yaml.h"
#include "design/gain_schedule_optimizer.h"
#include "slung_source_paths.h"
#include "stability/closed_loop_matrix.h"
#include "stability/stability_certificate.h"
#include "systems/controllers/paper_gain_schedule.h"

namespace slung {
namespace {

const std::string kScenarios = std::string(SLUNG_SOURCE_DIR) + "/examples/scenarios/";

// A tiny design: one scenario (point to point) at two masses over 4 s, few evaluations.
DesignConfig TinyConfig(int evaluations, const std::string& extra = "") {
  const std::string yaml =
      "name: tiny\n"
      "objective:\n"
      "  scenarios: [" +
      kScenarios +
      "paper-p2p-0.5kg.yaml]\n"
      "  masses: [0.3, 1.0]\n"
      "start: initial\n"
      "smooth_stage: {enabled: false}\n"
      "local_stage: {max_evaluations: " +
      std::to_string(evaluations) + ", initial_step: 0.3}\n" + extra;
  DesignConfig c = ParseDesignConfig(yaml, "tiny.yaml");
  for (Scenario& s : c.scenarios) s.duration = 4.0;
  return c;
}

TEST(ScheduleParametrizationTest, RoundTripsAndKeepsFixedGainsAndSymmetry) {
  DesignConfig c = TinyConfig(1);
  c.gains[static_cast<int>(KnotGain::kKdqZ)].fixed = true;
  c.gains[static_cast<int>(KnotGain::kKdqZ)].initial = 7.5;
  c.km.fixed = false;
  c.km.min = 0.1;
  c.km.max = 1.0;
  c.km.initial = 0.4;
  const ScheduleParametrization p(c);
  EXPECT_EQ(p.size(), 5 * 4 + 1);
  EXPECT_EQ(p.Names().size(), 21u);
  Eigen::VectorXd x =
      p.lower() +
      (p.upper() - p.lower()).cwiseProduct(Eigen::VectorXd::LinSpaced(p.size(), 0.1, 0.9));
  const KnotGainSchedule s = p.ToSchedule(x);
  for (const GainKnot& k : s.knots()) {
    EXPECT_EQ(k.gains.kdq.z(), 7.5);
    EXPECT_EQ(k.gains.kpq.x(), k.gains.kpq.y());
    EXPECT_EQ(k.gains.kpl.x(), k.gains.kpl.y());
    EXPECT_NEAR(k.gains.km, std::exp(x[p.size() - 1]), 1e-15);
  }
  EXPECT_LT((p.FromSchedule(s) - x).cwiseAbs().maxCoeff(), 1e-12);
  // A schedule outside the bounds is clamped into them.
  const Eigen::VectorXd clamped = p.FromSchedule(PaperGainSchedule());
  EXPECT_TRUE((clamped.array() >= p.lower().array()).all());
  EXPECT_TRUE((clamped.array() <= p.upper().array()).all());
}

TEST(MaxSpectralAbscissaTest, BlocksAgreeWithTheFullMatrix) {
  const PaperGainSchedule paper;
  const KnotGainSchedule s = ScheduleParametrization(TinyConfig(1))
                                 .ToSchedule(ScheduleParametrization(TinyConfig(1)).Initial());
  for (const GainSchedule* schedule :
       {static_cast<const GainSchedule*>(&paper), static_cast<const GainSchedule*>(&s)}) {
    for (double m : {0.0, 0.05, 0.5, 1.3}) {
      const double full = SpectralAbscissa(ClosedLoopMatrix(schedule->Evaluate(m), 1.0, 9.81));
      EXPECT_NEAR(MaxSpectralAbscissa(*schedule, {m}, 1.0, 9.81), full, 1e-9) << m;
    }
  }
  // Table 2 leaves the undamped pendulum at m = 0 (abscissa 0).
  EXPECT_NEAR(MaxSpectralAbscissa(paper, {0.0}, 1.0, 9.81), 0.0, 1e-9);
}

// The smooth stage's cost against an independent Kronecker-product Lyapunov solution.
TEST(SmoothStageCostTest, EqualsKroneckerTraceAndIsABarrierAtTheMargin) {
  const ScheduleParametrization p(TinyConfig(1));
  const KnotGainSchedule s = p.ToSchedule(p.Initial());
  const double sigma = 0.1;
  Matrix10d a = ClosedLoopMatrix(s.Evaluate(0.5), 1.0, 9.81);
  a.diagonal().array() += sigma;
  const Eigen::MatrixXd i10 = Eigen::MatrixXd::Identity(10, 10);
  // vec(AᵀP + PA) = (I ⊗ Aᵀ + Aᵀ ⊗ I) vec(P) (column-major vec).
  Eigen::MatrixXd big(100, 100);
  for (int r = 0; r < 10; ++r) {
    for (int c = 0; c < 10; ++c) {
      big.block(10 * r, 10 * c, 10, 10) =
          (r == c ? a.transpose().eval() : Eigen::MatrixXd::Zero(10, 10)) +
          a(c, r) * i10;  // (Aᵀ ⊗ I)_(r,c) = A(c, r) I
    }
  }
  const Eigen::VectorXd vec_p =
      big.fullPivLu().solve(-Eigen::Map<const Eigen::VectorXd>(i10.data(), 100));
  const double trace = Eigen::Map<const Eigen::MatrixXd>(vec_p.data(), 10, 10).trace();
  // The initial schedule is constant in mass, so the mean over masses is this one trace.
  EXPECT_NEAR(SmoothStageCost(s, {0.0, 0.5, 1.5}, sigma, 1.0, 9.81), trace, 1e-8 * trace);
  const double abscissa = MaxSpectralAbscissa(s, {0.5}, 1.0, 9.81);
  EXPECT_TRUE(std::isfinite(SmoothStageCost(s, {0.5}, -abscissa - 1e-3, 1.0, 9.81)));
  EXPECT_TRUE(std::isinf(SmoothStageCost(s, {0.5}, -abscissa + 1e-3, 1.0, 9.81)));
  EXPECT_TRUE(std::isinf(SmoothStageCost(PaperGainSchedule(), {0.0}, 0.0, 1.0, 9.81)));
}

TEST(EvaluateScheduleTest, SumsWeightedIaeInCaseOrderAndChecksConstraints) {
  DesignConfig c = TinyConfig(1);
  c.weights << 1.0, 2.0, 0.5, 3.0, 0.0;
  const ScheduleParametrization p(c);
  const KnotGainSchedule s = p.ToSchedule(p.Initial());
  const ScheduleEvaluation e = EvaluateSchedule(s, c, 2);
  ASSERT_EQ(e.cases.size(), 2u);
  EXPECT_EQ(e.cases[0].payload_mass, 0.3);
  EXPECT_EQ(e.cases[1].payload_mass, 1.0);
  double sum = 0.0, thrust = 0.0;
  for (const auto& k : e.cases) {
    ASSERT_FALSE(k.failed) << k.failure;
    sum += c.weights.dot(k.iae);
    thrust = std::max(thrust, k.max_thrust);
  }
  EXPECT_EQ(e.objective, sum);
  EXPECT_EQ(e.max_thrust, thrust);
  // Hover thrust alone is (m_q + m_p) g: the peak cannot be below it for the 1 kg case.
  EXPECT_GT(thrust, (1.008 + 1.0) * 9.81 * 0.99);
  EXPECT_TRUE(e.feasible());
  c.max_thrust = 0.5 * thrust;
  EXPECT_FALSE(EvaluateSchedule(s, c, 1).feasible());
}

TEST(EvaluateScheduleTest, UnstableScheduleIsNotFlownAndFailedFlightIsInfeasible) {
  DesignConfig c = TinyConfig(1);
  const ScheduleEvaluation paper = EvaluateSchedule(PaperGainSchedule(), c, 1);
  EXPECT_FALSE(paper.feasible());  // abscissa 0 at m = 0
  EXPECT_TRUE(paper.cases.empty());
  EXPECT_TRUE(std::isinf(paper.objective));
  // A flight that cannot finish (too few solver steps) is a failure, never a good objective.
  for (Scenario& s : c.scenarios) s.integrator.max_steps = 5;
  const ScheduleParametrization p(c);
  const ScheduleEvaluation e = EvaluateSchedule(p.ToSchedule(p.Initial()), c, 2);
  EXPECT_TRUE(e.simulation_failed);
  EXPECT_FALSE(e.feasible());
  EXPECT_TRUE(std::isinf(e.objective));
}

// The tiny design from a feasible start returns a feasible, certified schedule no worse than
// its start, and the same bytes on 1 and 2 threads.
TEST(DesignGainScheduleTest, TinyDesignIsFeasibleNoWorseAndThreadCountIndependent) {
  const DesignConfig c = TinyConfig(12);
  DesignOptions one;
  one.jobs = 1;
  int reports = 0;
  one.progress = [&](const DesignProgress& p) {
    ++reports;
    EXPECT_EQ(p.evaluations, reports);
  };
  const DesignResult r1 = DesignGainSchedule(c, one);
  ASSERT_TRUE(r1.start_evaluation.feasible());
  ASSERT_TRUE(r1.feasible);
  EXPECT_EQ(reports, r1.evaluations);
  EXPECT_LE(r1.evaluation.objective, r1.start_evaluation.objective);
  // Re-evaluated independently, the returned schedule meets every constraint.
  const ScheduleEvaluation again = EvaluateSchedule(*r1.schedule, c, 1);
  EXPECT_TRUE(again.feasible());
  EXPECT_EQ(again.objective, r1.evaluation.objective);
  CertificateOptions cert;
  cert.margin = c.margin;
  EXPECT_TRUE(CertifyGainSchedule(*r1.schedule, ParseMassRange("0:1.5:0.01"), cert).pass);

  DesignOptions two;
  two.jobs = 2;
  const DesignResult r2 = DesignGainSchedule(c, two);
  EXPECT_EQ(EmitGainSchedule(*r1.schedule), EmitGainSchedule(*r2.schedule));
  EXPECT_EQ(r1.evaluations, r2.evaluations);
}

// A start detuned on purpose (sluggish horizontal position gains) next to a point known to be
// better (the default gains, evaluated here): the design must strictly improve on its start.
TEST(DesignGainScheduleTest, DetunedStartIsStrictlyImproved) {
  const DesignConfig good = TinyConfig(12);
  DesignConfig detuned = good;
  detuned.gains[static_cast<int>(KnotGain::kKpqXy)].initial = 0.3;
  detuned.gains[static_cast<int>(KnotGain::kKdqXy)].initial = 1.0;
  const ScheduleParametrization pg(good), pd(detuned);
  const double better = EvaluateSchedule(pg.ToSchedule(pg.Initial()), good, 2).objective;
  const ScheduleEvaluation start = EvaluateSchedule(pd.ToSchedule(pd.Initial()), detuned, 2);
  ASSERT_TRUE(start.feasible());
  ASSERT_LT(better, 0.9 * start.objective) << "the known better point is better";
  const DesignResult r = DesignGainSchedule(detuned);
  ASSERT_TRUE(r.feasible);
  EXPECT_EQ(r.start_evaluation.objective, start.objective);
  EXPECT_LT(r.evaluation.objective, 0.99 * start.objective)
      << "start " << start.objective << ", known better " << better;
}

TEST(DesignGainScheduleTest, SmoothStageStartIsWithinTheMarginAndLowersTheH2Cost) {
  DesignConfig c = TinyConfig(0, "");
  c.start = "smooth";
  c.smooth_enabled = true;
  c.smooth_max_iterations = 15;
  c.masses = {0.5};
  const DesignResult r = DesignGainSchedule(c);
  ASSERT_TRUE(std::isfinite(r.smooth_cost_start));
  EXPECT_LT(r.smooth_cost, r.smooth_cost_start);
  EXPECT_TRUE(std::isfinite(r.smooth_cost));
  EXPECT_EQ(r.local_status, "not run");
}

// The feasibility branch on a problem with a known answer: a stability margin between the
// spectral abscissa of the default gains (the start, so infeasible) and that of stiffer
// horizontal gains (feasible, evaluated here). The design must leave the infeasible start for
// a schedule that, re-evaluated independently, meets the margin.
TEST(DesignGainScheduleTest, InfeasibleStartReachesFeasibilityWhenAFeasiblePointIsKnown) {
  DesignConfig c = TinyConfig(30);
  DesignConfig stiff = c;
  stiff.gains[static_cast<int>(KnotGain::kKpqXy)].initial = 2.0;
  stiff.gains[static_cast<int>(KnotGain::kKdqXy)].initial = 3.0;
  const ScheduleParametrization pc(c), ps(stiff);
  const ScheduleEvaluation start = EvaluateSchedule(pc.ToSchedule(pc.Initial()), c, 2);
  const ScheduleEvaluation known = EvaluateSchedule(ps.ToSchedule(ps.Initial()), stiff, 2);
  ASSERT_TRUE(start.feasible());
  ASSERT_TRUE(known.feasible());
  ASSERT_LT(known.max_abscissa, start.max_abscissa - 0.05) << "the stiff gains are faster";
  c.margin = -0.5 * (known.max_abscissa + start.max_abscissa);
  ASSERT_FALSE(EvaluateSchedule(pc.ToSchedule(pc.Initial()), c, 2).feasible());
  ASSERT_TRUE(EvaluateSchedule(ps.ToSchedule(ps.Initial()), c, 2).feasible());

  const DesignResult r = DesignGainSchedule(c);
  EXPECT_FALSE(r.start_evaluation.feasible());
  ASSERT_TRUE(r.feasible) << "margin " << c.margin << ", start abscissa " << start.max_abscissa
                          << ", known point " << known.max_abscissa;
  const ScheduleEvaluation again = EvaluateSchedule(*r.schedule, c, 1);
  EXPECT_TRUE(again.feasible());
  EXPECT_LE(again.max_abscissa, -c.margin);
  EXPECT_EQ(again.objective, r.evaluation.objective);
}

// An infeasible start: the design either reaches feasibility (and then the result is
// certified) or says it found none; it never reports the infeasible start as a result.
TEST(DesignGainScheduleTest, InfeasibleStartIsNeverReturnedAsFeasible) {
  DesignConfig c = TinyConfig(10);
  // Little swing damping at every knot: the pendulum modes sit right of −σ.
  c.gains[static_cast<int>(KnotGain::kKdl)].initial = 0.1;
  c.gains[static_cast<int>(KnotGain::kKpl)].initial = 0.1;
  c.gains[static_cast<int>(KnotGain::kKdqXy)].initial = 0.5;
  c.margin = 0.3;
  const DesignResult r = DesignGainSchedule(c);
  EXPECT_FALSE(r.start_evaluation.stability_ok);
  if (r.feasible) {
    EXPECT_TRUE(EvaluateSchedule(*r.schedule, c, 2).feasible());
    CertificateOptions cert;
    cert.margin = c.margin;
    EXPECT_TRUE(CertifyGainSchedule(*r.schedule, ParseMassRange("0:1.5:0.01"), cert).pass);
  } else {
    EXPECT_FALSE(r.evaluation.feasible());
  }

  // An impossible thrust limit (below hover): nothing is feasible and the design says so.
  DesignConfig impossible = TinyConfig(4);
  impossible.max_thrust = 5.0;
  const DesignResult none = DesignGainSchedule(impossible);
  EXPECT_FALSE(none.feasible);
  EXPECT_FALSE(none.evaluation.feasible());
}

}  // namespace
}  // namespace slung
