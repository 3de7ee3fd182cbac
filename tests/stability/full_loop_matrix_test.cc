// The hover loop with model mismatch and the attitude dynamics: the mismatched loop against
// finite differences of an independent Newton–Euler loop, the tolerated ranges at their edges,
// and the minimum attitude bandwidth bracketed by two simulated flights.
#include "stability/full_loop_matrix.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <memory>

#include "closed_loop/scenario_runner.h"
#include "config/gain_schedule_yaml.h"
#include "config/scenario.h"
#include "slung_source_paths.h"
#include "stability/closed_loop_matrix.h"
#include "systems/controllers/paper_gain_schedule.h"
#include "tests/stability/reference_closed_loop.h"

namespace slung {
namespace {

double Abscissa(const PositionGains& k, const FullLoopParameters& p) {
  return SpectralAbscissa(FullHoverLoopMatrix(k, p));
}

// The controller assumes L̂ = 1 m and m̂_q = 1.008 kg; the plant has other values. The
// Newton–Euler reference hovers at the offset e_z* where (m̂_q + m_p)(g + u_z) = (m_q + m_p) g.
TEST(FullLoopMatrixTest, MismatchMatchesFiniteDifferencesOfTheReferenceLoop) {
  const PaperGainSchedule paper;
  for (double mp : {0.5, 1.0}) {
    for (double l_true : {0.6, 1.0, 1.7}) {
      for (double mq_true : {0.8, 1.008, 1.3}) {
        FullLoopParameters p;
        p.payload_mass = mp;
        p.cable_length = l_true;
        p.quadrotor_mass = mq_true;
        const PositionGains k = paper.Evaluate(mp);
        testing::ReferenceClosedLoop ref;
        ref.quadrotor_mass = mq_true;
        ref.payload_mass = mp;
        ref.cable_length = l_true;
        ref.assumed_cable_length = 1.0;
        ref.assumed_quadrotor_mass = 1.008;
        ref.gains = [&](double m) { return paper.Evaluate(m); };
        ref.estimate_is_state = false;
        testing::Vector11d x = testing::Vector11d::Zero();
        const double uz = 9.81 * ((mq_true + mp) / (1.008 + mp) - 1.0);
        x(2) = -uz / k.kpq(2);
        x(10) = mp;
        ASSERT_LT(ref.Derivative(x).norm(), 1e-12) << "not an equilibrium";
        const Eigen::MatrixXd fd = ref.Jacobian(x).topLeftCorner(10, 10);
        const Eigen::MatrixXd a = MismatchedClosedLoopMatrix(k, p);
        EXPECT_LT((fd - a).cwiseAbs().maxCoeff(), 1e-6)
            << "m_p " << mp << " L " << l_true << " m_q " << mq_true << "\n"
            << fd << "\n\n"
            << a;
      }
    }
  }
}

TEST(FullLoopMatrixTest, PerfectAttitudeAndNoMismatchIsA2) {
  const PaperGainSchedule paper;
  FullLoopParameters p;
  p.payload_mass = 0.7;
  const PositionGains k = paper.Evaluate(0.7);
  EXPECT_LT((MismatchedClosedLoopMatrix(k, p) - Eigen::MatrixXd(ClosedLoopMatrix(k, 1.0, 9.81)))
                .cwiseAbs()
                .maxCoeff(),
            1e-14);
  // A fast attitude loop approaches A2's spectral abscissa (first order in 1/ω).
  p.attitude_frequency = 3000.0;
  EXPECT_NEAR(Abscissa(k, p), SpectralAbscissa(ClosedLoopMatrix(k, 1.0, 9.81)), 0.01);
}

// The reported edges are edges: inside passes, just outside fails (abscissa computed here).
TEST(FullLoopMatrixTest, ToleratedRangesAndBandwidthAreEdges) {
  const auto designed =
      LoadGainSchedule(std::string(SLUNG_SOURCE_DIR) + "/examples/schedules/designed.yaml");
  const double sigma = 0.3;
  for (double mp : {0.25, 1.0}) {
    FullLoopParameters p;
    p.payload_mass = mp;
    const PositionGains k = designed->Evaluate(mp);
    // An edge inside the scan: passes 0.2 % inside, fails 0.2 % outside; an open edge: the
    // scan's end passes.
    auto check_edge = [&](double FullLoopParameters::*field, double edge, bool open,
                          double outward) {
      FullLoopParameters q = p;
      q.*field = open ? edge : edge / std::pow(1.002, outward);
      EXPECT_LE(Abscissa(k, q), -sigma) << mp << " " << edge;
      if (open) return;
      q.*field = edge * std::pow(1.002, outward);
      EXPECT_GT(Abscissa(k, q), -sigma) << mp << " " << edge;
    };
    const ToleratedRange l = CableLengthRange(k, p, sigma);
    check_edge(&FullLoopParameters::cable_length, l.lo, l.lo_open, -1.0);
    check_edge(&FullLoopParameters::cable_length, l.hi, l.hi_open, 1.0);
    EXPECT_FALSE(l.hi_open);
    const ToleratedRange m = QuadrotorMassRange(k, p, sigma);
    check_edge(&FullLoopParameters::quadrotor_mass, m.lo, m.lo_open, -1.0);
    check_edge(&FullLoopParameters::quadrotor_mass, m.hi, m.hi_open, 1.0);
    FullLoopParameters q = p;
    const double w = MinimumAttitudeBandwidth(k, p, sigma);
    q.attitude_frequency = w * 1.002;
    EXPECT_LE(Abscissa(k, q), -sigma);
    q.attitude_frequency = w * 0.998;
    EXPECT_GT(Abscissa(k, q), -sigma);
  }
}

// Table 2 at 0.5 kg: the full loop needs ω_att above ω* (≈ 3.4 rad/s at ζ = 0.9). Flown (the
// whole nonlinear diagram, with the mass estimator) from a 0.02 rad swing, the loop at 1.4 ω*
// settles and the loop at 0.7 ω* does not.
TEST(FullLoopMatrixTest, MinimumBandwidthIsBracketedByTwoFlights) {
  const double mp = 0.5;
  FullLoopParameters p;
  p.payload_mass = mp;
  const PositionGains k = PaperGainSchedule().Evaluate(mp);
  const double w = MinimumAttitudeBandwidth(k, p, 0.0);
  ASSERT_GT(w, 1.0);
  auto fly = [&](double frequency) {
    Scenario s;
    s.name = "bandwidth";
    s.vehicle.payload_mass = mp;
    s.gain_schedule = std::make_shared<PaperGainSchedule>();
    s.initial_mass_estimate = mp;
    s.drag_enabled = false;
    s.trajectory.type = TrajectorySpec::Type::kSetPoint;
    s.trajectory.set_point = Eigen::Vector3d(1.0, 1.0, 1.0);
    s.initial_position = s.trajectory.set_point;
    s.initial_swing = Eigen::Vector2d(0.02, 0.02);
    s.attitude_natural_frequency = frequency;
    s.duration = 40.0;
    double late = 0.0;  // largest swing over the last 5 s
    try {
      const FlightResult r = RunScenario(s);
      const int a = r.log.ColumnIndex("alpha"), b = r.log.ColumnIndex("beta");
      for (int i = 0; i < r.log.size(); ++i) {
        if (r.log.time(i) < s.duration - 5.0) continue;
        late = std::max({late, std::abs(r.log.value(i, a)), std::abs(r.log.value(i, b))});
      }
    } catch (const std::exception&) {
      late = INFINITY;  // the flight failed: it diverged
    }
    return late;
  };
  FullLoopParameters q = p;
  q.attitude_frequency = 1.4 * w;
  ASSERT_LT(Abscissa(k, q), 0.0);
  q.attitude_frequency = 0.7 * w;
  ASSERT_GT(Abscissa(k, q), 0.0);
  EXPECT_LT(fly(1.4 * w), 0.005);
  EXPECT_GT(fly(0.7 * w), 0.02);
}

}  // namespace
}  // namespace slung
