#include <gtest/gtest.h>

#include <cmath>

#include "config/design_config.h"
#include "config/gain_schedule_yaml.h"
#include "design/design_constraints.h"
#include "design/gain_schedule_optimizer.h"
#include "slung_source_paths.h"
#include "stability/closed_loop_matrix.h"
#include "stability/full_loop_matrix.h"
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

// The expected work changes only the order in which the flights start: each result stays at
// its (scenario, mass) place with the same bits, and the work it reports is the flight's.
TEST(FlyCasesTest, ExpectedWorkReordersTheFlightsNotTheResults) {
  const DesignConfig c = TinyConfig(1);
  const ScheduleParametrization p(c);
  const KnotGainSchedule s = p.ToSchedule(p.Initial());
  const std::vector<double> masses = {0.2, 0.6, 1.0, 1.4};
  const auto plain = FlyCases(s, c.scenarios, masses, c.log_period, 2);
  ASSERT_EQ(plain.size(), 4u);
  const int samples = static_cast<int>(std::floor(4.0 / c.log_period + 0.5)) + 1;
  for (const FlightCaseResult& r : plain) {
    ASSERT_FALSE(r.failed) << r.failure;
    EXPECT_GT(r.work, samples);  // every log sample plus at least one RHS per step
  }
  const std::vector<double> lightest_first = {1.0, 2.0, 3.0, 4.0};
  const std::vector<double> wrong_size = {1.0};
  for (const auto& hint : {lightest_first, wrong_size}) {
    for (int jobs : {1, 2}) {
      const auto ordered = FlyCases(s, c.scenarios, masses, c.log_period, jobs, false, hint);
      ASSERT_EQ(ordered.size(), plain.size());
      for (size_t i = 0; i < plain.size(); ++i) {
        EXPECT_EQ(ordered[i].payload_mass, masses[i]);
        EXPECT_EQ(ordered[i].iae, plain[i].iae) << i;
        EXPECT_EQ(ordered[i].max_thrust, plain[i].max_thrust) << i;
        EXPECT_EQ(ordered[i].work, plain[i].work) << i;
      }
    }
  }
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

// The smooth stage alone (no flights after its start): its gradients run on the design's
// threads, and the stage's result, its cost and the schedule are the same on 1 and 2 threads.
TEST(DesignGainScheduleTest, SmoothStageIsThreadCountIndependent) {
  DesignConfig c = TinyConfig(0);
  c.start = "smooth";
  c.smooth_enabled = true;
  c.smooth_max_iterations = 8;
  DesignOptions one, two;
  one.jobs = 1;
  two.jobs = 2;
  const DesignResult r1 = DesignGainSchedule(c, one);
  const DesignResult r2 = DesignGainSchedule(c, two);
  ASSERT_TRUE(std::isfinite(r1.smooth_cost));
  EXPECT_LT(r1.smooth_cost, r1.smooth_cost_start) << r1.smooth_status;
  EXPECT_EQ(r1.smooth_cost, r2.smooth_cost);
  EXPECT_EQ(r1.smooth_status, r2.smooth_status);
  EXPECT_EQ(EmitGainSchedule(*r1.schedule), EmitGainSchedule(*r2.schedule));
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

// A disturbance-adaptive design whose only free variable is the horizontal adaptation rate:
// every knot gain fixed, one 10-s flight in the 3 m/s steady wind at 0.8 kg, where the steady
// offset decays at the slow pole the rate sets.
DesignConfig WindRateConfig(int evaluations) {
  const std::string yaml =
      "name: wind-rate\n"
      "parametrisation:\n"
      "  controller: disturbance_adaptive\n"
      "  gains: {kpq_xy: {fixed: 1}, kpq_z: {fixed: 6}, kdq_xy: {fixed: 3}, kdq_z: {fixed: 7},\n"
      "          kpl: {fixed: 2}, kdl: {fixed: 1.5}}\n"
      "objective:\n"
      "  scenarios: [" +
      kScenarios +
      "steady-wind-disturbance-adaptive.yaml]\n"
      "  masses: [0.8]\n"
      "start: initial\n"
      "smooth_stage: {enabled: false}\n"
      "local_stage: {max_evaluations: " +
      std::to_string(evaluations) + ", initial_step: 0.3}\n";
  DesignConfig c = ParseDesignConfig(yaml, "wind-rate.yaml");
  for (Scenario& s : c.scenarios) s.duration = 10.0;
  return c;
}

// The rate is a decision variable: from its default (1/s), which leaves part of the wind's
// offset after 10 s, the design moves it and strictly lowers the objective; the result is
// certified by slung verify's certificate of the 14-state loop at the designed rate.
TEST(DesignGainScheduleTest, DisturbanceRateIsDesignedAwayFromItsDefault) {
  const DesignConfig c = WindRateConfig(10);
  const ScheduleParametrization p(c);
  ASSERT_EQ(p.size(), 1);
  EXPECT_EQ(p.Names(), std::vector<std::string>{"rate_xy"});
  EXPECT_EQ(p.ToDisturbance(p.Initial()).rate, Eigen::Vector3d(1, 1, 0));
  const DesignResult r = DesignGainSchedule(c);
  ASSERT_TRUE(r.start_evaluation.feasible());
  ASSERT_TRUE(r.feasible);
  EXPECT_NE(r.disturbance.rate.x(), 1.0);
  EXPECT_EQ(r.disturbance.rate.y(), r.disturbance.rate.x());
  EXPECT_EQ(r.disturbance.rate.z(), 0.0);
  EXPECT_EQ(r.disturbance.leakage, Eigen::Vector3d(0, 0, 1));
  EXPECT_LT(r.evaluation.objective, 0.99 * r.start_evaluation.objective)
      << "designed rate " << r.disturbance.rate.x();
  // Re-evaluated independently at the designed rate: the same flights, the same objective.
  const ScheduleEvaluation again = EvaluateSchedule(*r.schedule, c, 2, nullptr, &r.disturbance);
  EXPECT_EQ(again.objective, r.evaluation.objective);
  CertificateOptions cert;
  cert.margin = c.margin;
  cert.disturbance_adaptive = true;
  cert.disturbance = r.disturbance;
  EXPECT_TRUE(CertifyGainSchedule(*r.schedule, ParseMassRange("0:1.5:0.01"), cert).pass);
}

// A disturbance-adaptive design's grid constraint is the 14-state loop's: a rate that the
// integrator's phase lag destabilises is refused (and not flown) although A2, which has no
// rate, keeps its margin; the closed-form Routh-Hurwitz conditions of the certificate agree.
TEST(EvaluateScheduleTest, DisturbanceDesignCertifiesTheAugmentedLoop) {
  const DesignConfig c = WindRateConfig(1);
  const ScheduleParametrization p(c);
  const KnotGainSchedule schedule = p.ToSchedule(p.Initial());
  const std::vector<double> grid = c.StabilityMasses();
  EXPECT_LE(MaxSpectralAbscissa(schedule, grid, 1.0, 9.81), -c.margin);
  const ScheduleEvaluation slow = EvaluateSchedule(schedule, c, 1);
  EXPECT_TRUE(slow.feasible());
  EXPECT_LE(slow.max_abscissa, -c.margin);
  DisturbanceEstimatorParameters fast = p.ToDisturbance(p.Initial());
  fast.rate << 8.0, 8.0, 0.0;
  const ScheduleEvaluation e = EvaluateSchedule(schedule, c, 1, nullptr, &fast);
  EXPECT_FALSE(e.stability_ok);
  EXPECT_GT(e.max_abscissa, 0.0);
  EXPECT_TRUE(e.cases.empty());
  CertificateOptions cert;
  cert.disturbance_adaptive = true;
  cert.disturbance = fast;
  const StabilityCertificate refused = CertifyGainSchedule(schedule, grid, cert);
  EXPECT_FALSE(refused.pass);
  bool any_condition_fails = false;
  for (const MassCertificate& m : refused.masses) any_condition_fails |= !m.routh_hurwitz_pass;
  EXPECT_TRUE(any_condition_fails);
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

  // The feasibility phase stops at its first feasible point: no evaluation of that stage
  // follows one that is feasible.
  DesignOptions options;
  bool feasible_seen = false;
  int feasibility_after_feasible = 0;
  options.progress = [&](const DesignProgress& p) {
    if (p.stage != "feasibility") return;
    if (feasible_seen) ++feasibility_after_feasible;
    feasible_seen |= p.feasible;
  };
  const DesignResult r = DesignGainSchedule(c, options);
  EXPECT_TRUE(feasible_seen);
  EXPECT_EQ(feasibility_after_feasible, 0);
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

// ---------------------------------------------------------------------------------------------
// The further constraints (design/design_constraints.h).

const std::string kSchedules = std::string(SLUNG_SOURCE_DIR) + "/examples/schedules/";

// The four rotor thrusts of an X frame, derived by hand: rotor i at (±a, ±a), a = l/√2, so a
// roll torque τ_x = Σ y_i t_i moves each rotor by ±τ_x/(4a), a yaw torque τ_z = Σ ±c t_i by
// ±τ_z/(4c), and the thrust splits evenly.
TEST(RotorThrustRangeTest, MatchesTheArmGeometry) {
  const RotorConfiguration rotors;  // X, l = 0.17 m, c = 0.016 m
  TimeSeries log(4, {"thrust", "tau_x", "tau_y", "tau_z"});
  log.Append(0.0, Eigen::Vector4d(20.0, 0.0, 0.0, 0.0));
  Eigen::Vector2d r = RotorThrustRange(log, rotors);
  EXPECT_NEAR(r[0], 5.0, 1e-12);
  EXPECT_NEAR(r[1], 5.0, 1e-12);
  const double a = 0.17 / std::sqrt(2.0);
  log.Append(0.01, Eigen::Vector4d(20.0, 0.3, 0.0, 0.0));
  r = RotorThrustRange(log, rotors);
  EXPECT_NEAR(r[0], 5.0 - 0.3 / (4 * a), 1e-12);
  EXPECT_NEAR(r[1], 5.0 + 0.3 / (4 * a), 1e-12);
  TimeSeries yaw(4, {"thrust", "tau_x", "tau_y", "tau_z"});
  yaw.Append(0.0, Eigen::Vector4d(16.0, 0.0, 0.0, 0.02));
  r = RotorThrustRange(yaw, rotors);
  EXPECT_NEAR(r[0], 4.0 - 0.02 / (4 * 0.016), 1e-12);
  EXPECT_NEAR(r[1], 4.0 + 0.02 / (4 * 0.016), 1e-12);
}

// A rotor limit between the peak rotor command of the default gains and that of softer gains:
// the default start violates it, the soft point meets it exactly as computed from its flights,
// and the design leaves the violating start for a schedule that meets it when re-evaluated.
TEST(DesignConstraintsTest, RotorLimitRefusesTheStartAndTheDesignRepairsIt) {
  DesignConfig c = TinyConfig(30, "constraints: {rotor_limits: true}\n");
  DesignConfig soft = c;
  soft.gains[static_cast<int>(KnotGain::kKpqXy)].initial = 0.4;
  soft.gains[static_cast<int>(KnotGain::kKpqZ)].initial = 3.0;
  const ScheduleParametrization pc(c), ps(soft);
  const ScheduleEvaluation start = EvaluateSchedule(pc.ToSchedule(pc.Initial()), c, 2);
  const ScheduleEvaluation known = EvaluateSchedule(ps.ToSchedule(ps.Initial()), soft, 2);
  ASSERT_EQ(start.constraints.size(), 1u);
  double peak_start = 0.0, peak_soft = 0.0;
  for (const auto& k : start.cases) peak_start = std::max(peak_start, k.max_rotor_thrust);
  for (const auto& k : known.cases) peak_soft = std::max(peak_soft, k.max_rotor_thrust);
  // The default 0-6 N rotors: a scenario without `rotors:` is checked against them.
  double excess = -1e300;
  for (const auto& k : start.cases) {
    excess = std::max({excess, k.max_rotor_thrust - 6.0, 0.0 - k.min_rotor_thrust});
  }
  EXPECT_EQ(start.constraints[0].value, excess);
  ASSERT_LT(peak_soft, peak_start - 0.2);
  // Hover of the 1-kg case alone asks (m_q + m_p) g / 4 of every rotor.
  EXPECT_GT(peak_soft, (1.008 + 1.0) * 9.81 / 4.0);
  const double limit = 0.75 * peak_start + 0.25 * peak_soft;
  for (Scenario& s : c.scenarios) {
    s.rotors.enabled = true;
    s.rotors.configuration.max_thrust = limit;
  }
  soft.scenarios = c.scenarios;
  const ScheduleEvaluation refused = EvaluateSchedule(pc.ToSchedule(pc.Initial()), c, 2);
  EXPECT_GT(refused.constraints[0].value, 0.0);
  EXPECT_FALSE(refused.feasible());
  const ScheduleEvaluation met = EvaluateSchedule(ps.ToSchedule(ps.Initial()), soft, 2);
  // The same flights (nothing is clipped) up to the integrator's steps around the mixer.
  EXPECT_NEAR(met.constraints[0].value, peak_soft - limit, 1e-4);
  EXPECT_TRUE(met.feasible());

  const DesignResult r = DesignGainSchedule(c);
  EXPECT_FALSE(r.start_evaluation.feasible());
  ASSERT_TRUE(r.feasible) << "start peak " << peak_start << " N, limit " << limit << " N";
  const ScheduleEvaluation again = EvaluateSchedule(*r.schedule, c, 1);
  EXPECT_TRUE(again.feasible());
  for (const auto& k : again.cases) EXPECT_LE(k.max_rotor_thrust, limit);
}

// Against itself a schedule meets the reference constraint with value −tolerance exactly; with
// less swing damping the swing channels end worse and it is refused; and a design held to its
// start's channels keeps every channel of every case at or below them.
TEST(DesignConstraintsTest, ReferenceRefusesAWorseChannelAndHoldsTheDesign) {
  DesignConfig c = TinyConfig(12);
  const ScheduleParametrization p(c);
  const KnotGainSchedule start = p.ToSchedule(p.Initial());
  c.reference_enabled = true;
  c.reference_schedule = std::make_shared<KnotGainSchedule>(start);
  c.reference_tolerance = 0.02;
  const DesignConstraints constraints(c, 2);
  const ScheduleEvaluation self = EvaluateSchedule(start, c, 2, &constraints);
  ASSERT_EQ(self.constraints.size(), 1u);
  EXPECT_EQ(self.constraints[0].name, "reference");
  EXPECT_NEAR(self.constraints[0].value, -0.02, 1e-15);
  EXPECT_TRUE(self.feasible());

  DesignConfig weak = c;
  weak.gains[static_cast<int>(KnotGain::kKdl)].initial = 0.3;
  const ScheduleParametrization pw(weak);
  const ScheduleEvaluation e = EvaluateSchedule(pw.ToSchedule(pw.Initial()), c, 2, &constraints);
  double worst = -1e300;
  for (size_t i = 0; i < e.cases.size(); ++i) {
    for (int k = 0; k < 5; ++k) {
      worst = std::max(worst, e.cases[i].iae[k] / constraints.reference_cases()[i].iae[k] - 1.02);
    }
  }
  EXPECT_NEAR(e.constraints[0].value, worst, 1e-12);
  EXPECT_GT(worst, 0.0);
  EXPECT_TRUE(e.stability_ok && e.thrust_ok);
  EXPECT_FALSE(e.feasible());

  c.reference_tolerance = 0.0;
  const DesignResult held = DesignGainSchedule(c);
  ASSERT_TRUE(held.feasible);
  const ScheduleEvaluation again = EvaluateSchedule(*held.schedule, c, 1);
  EXPECT_TRUE(again.feasible());
  for (size_t i = 0; i < again.cases.size(); ++i) {
    for (int k = 0; k < 5; ++k) {
      EXPECT_LE(again.cases[i].iae[k], constraints.reference_cases()[i].iae[k]) << i << " " << k;
    }
  }
  EXPECT_LE(held.evaluation.objective, held.start_evaluation.objective);
}

// The constraint values of the guarantees for a schedule whose grid check passes.
std::vector<ConstraintValue> Guarantees(const GainSchedule& s, const DesignConfig& c) {
  ScheduleEvaluation e;
  e.max_abscissa = MaxSpectralAbscissa(s, c.StabilityMasses(), 1.0, 9.81);
  EXPECT_LT(e.max_abscissa, 0.0);
  return DesignConstraints(c, 1).Evaluate(s, e);
}

// The narrow-band schedule passes the grid (0.05 kg) but not the continuum certificate.
TEST(DesignConstraintsTest, ContinuumRefusesTheBandBetweenGridPoints) {
  DesignConfig c = TinyConfig(1,
                              "constraints: {continuum: true, margin: 0, "
                              "stability_masses: {min: 0, max: 1.5, step: 0.05}}\n");
  const auto band = LoadGainSchedule(kSchedules + "narrow-band-example.yaml");
  const auto designed = LoadGainSchedule(kSchedules + "designed.yaml");
  EXPECT_EQ(Guarantees(*band, c).at(0).value, 1.0);
  EXPECT_EQ(Guarantees(*designed, c).at(0).value, -1.0);
}

// Bracketed by stability/'s own scans of the full loop (CableLengthRange,
// MinimumAttitudeBandwidth) for designed.yaml at 1 kg with σ = 0.3.
TEST(DesignConstraintsTest, ModelUncertaintyIsBracketedByTheToleratedRanges) {
  DesignConfig c =
      TinyConfig(1, "constraints: {margin: 0.3, stability_masses: {min: 1, max: 1}}\n");
  c.uncertainty_enabled = true;
  const auto designed = LoadGainSchedule(kSchedules + "designed.yaml");
  FullLoopParameters p = NominalFullLoop(c.scenarios.front());
  p.payload_mass = 1.0;
  p.attitude_frequency = 3000.0;
  const ToleratedRange l = CableLengthRange(designed->Evaluate(1.0), p, 0.3);
  ASSERT_FALSE(l.hi_open);
  c.uncertainty_attitude_frequency = 3000.0;
  c.uncertainty_cable_min = 1.0;
  c.uncertainty_cable_max = 0.99 * l.hi;
  EXPECT_LE(Guarantees(*designed, c).at(0).value, 0.0);
  c.uncertainty_cable_max = 1.01 * l.hi;
  EXPECT_GT(Guarantees(*designed, c).at(0).value, 0.0);

  p.attitude_frequency = 30.0;
  const double w = MinimumAttitudeBandwidth(designed->Evaluate(1.0), p, 0.3);
  c.uncertainty_cable_max = 1.0;
  c.uncertainty_attitude_frequency = 1.01 * w;
  EXPECT_LE(Guarantees(*designed, c).at(0).value, 0.0);
  c.uncertainty_attitude_frequency = 0.99 * w;
  EXPECT_GT(Guarantees(*designed, c).at(0).value, 0.0);
}

// Table 2 over [0.05, 1.5] kg (σ = 0) has no common Lyapunov matrix, but P(m) is certified up
// to 11.07 kg/s (docs/stability.md §12): refused for any rate and for 20 kg/s, met for 5 kg/s.
TEST(DesignConstraintsTest, MovingEstimateNeedsTheRateTheCertificateCovers) {
  DesignConfig c = TinyConfig(1,
                              "constraints: {margin: 0, stability_masses: {min: 0.05, max: "
                              "1.5, step: 0.05}, moving_estimate: {}}\n");
  const PaperGainSchedule paper;
  EXPECT_GT(Guarantees(paper, c).at(0).value, 0.0);
  c.moving_rate = 20.0;
  EXPECT_GT(Guarantees(paper, c).at(0).value, 0.0);
  c.moving_rate = 5.0;
  EXPECT_LE(Guarantees(paper, c).at(0).value, 0.0);
}

}  // namespace
}  // namespace slung
