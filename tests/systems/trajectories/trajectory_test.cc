#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

#include "systems/trajectories/helix_trajectory.h"
#include "systems/trajectories/minimum_jerk_trajectory.h"
#include "systems/trajectories/set_point_trajectory.h"

namespace slung {
namespace {

// Central differences of position and velocity agree with the analytic velocity and
// acceleration to O(h²).
void ExpectDerivativesConsistent(const Trajectory& traj, double t0, double t1, double tol) {
  const double h = 1e-5;
  for (int i = 0; i <= 400; ++i) {
    const double t = t0 + (t1 - t0) * i / 400.0;
    const ReferenceSample s = traj.Evaluate(t);
    const ReferenceSample lo = traj.Evaluate(t - h);
    const ReferenceSample hi = traj.Evaluate(t + h);
    EXPECT_LT(((hi.position - lo.position) / (2 * h) - s.velocity).norm(), tol) << "t=" << t;
    EXPECT_LT(((hi.velocity - lo.velocity) / (2 * h) - s.acceleration).norm(), tol) << "t=" << t;
  }
}

TEST(SetPointTrajectoryTest, ConstantWithZeroDerivatives) {
  SetPointTrajectory traj(Eigen::Vector3d(1, 1, 1));
  for (double t : {0.0, 1.0, 100.0}) {
    const ReferenceSample s = traj.Evaluate(t);
    EXPECT_EQ(s.position, Eigen::Vector3d(1, 1, 1));
    EXPECT_EQ(s.velocity.norm(), 0.0);
    EXPECT_EQ(s.acceleration.norm(), 0.0);
  }
}

TEST(HelixTrajectoryTest, PaperDefaultsAndDerivatives) {
  HelixTrajectory traj;
  for (double t : {0.0, 1.3, 7.0, 20.0}) {
    const ReferenceSample s = traj.Evaluate(t);
    EXPECT_NEAR(
        (s.position - Eigen::Vector3d(std::cos(0.3 * t), std::sin(0.3 * t), 0.3 * t)).norm(), 0.0,
        1e-15);
    // Horizontal circle: |a| = r ω² pointing to the axis, speed r ω horizontally.
    EXPECT_NEAR(s.acceleration.norm(), 0.09, 1e-15);
    EXPECT_NEAR(s.velocity.head<2>().norm(), 0.3, 1e-15);
    EXPECT_NEAR(s.acceleration.head<2>().dot(s.position.head<2>()), -0.09, 1e-15);
  }
  ExpectDerivativesConsistent(traj, 0.0, 30.0, 1e-8);
  HelixParameters p;
  p.radius = 2.0;
  p.angular_rate = -1.1;
  p.climb_rate = -0.4;
  p.center = Eigen::Vector3d(1, 2, 3);
  HelixTrajectory other(p);
  ExpectDerivativesConsistent(other, -3.0, 10.0, 1e-8);
  EXPECT_NEAR((other.Evaluate(0.0).position - Eigen::Vector3d(3, 2, 3)).norm(), 0.0, 1e-15);
}

TEST(MinimumJerkTrajectoryTest, HitsWaypointsAtRest) {
  std::vector<Waypoint> wps = {
      {0.5, {0, 0, 0}}, {2.0, {1, 1, 1}}, {3.0, {1, -2, 0.5}}, {6.0, {-1, 0, 2}}};
  MinimumJerkTrajectory traj(wps);
  for (const Waypoint& w : wps) {
    for (double dt : {0.0, -1e-12, 1e-12}) {
      const ReferenceSample s = traj.Evaluate(w.time + dt);
      EXPECT_LT((s.position - w.position).norm(), 1e-9);
      EXPECT_LT(s.velocity.norm(), 1e-9);
      EXPECT_LT(s.acceleration.norm(), 1e-9);
    }
  }
  // Holds outside the waypoint times.
  EXPECT_EQ(traj.Evaluate(-5.0).position, wps.front().position);
  EXPECT_EQ(traj.Evaluate(100.0).position, wps.back().position);
  EXPECT_EQ(traj.Evaluate(100.0).velocity.norm(), 0.0);
  // Between waypoints, derivatives are consistent (away from the C² junctions, where the
  // central difference straddles two segments but is still accurate to O(h)).
  ExpectDerivativesConsistent(traj, 0.0, 7.0, 1e-4);
  for (size_t i = 0; i + 1 < wps.size(); ++i) {
    ExpectDerivativesConsistent(traj, wps[i].time + 1e-3, wps[i + 1].time - 1e-3, 1e-7);
  }
}

TEST(MinimumJerkTrajectoryTest, SegmentMatchesClosedForm) {
  // Symmetry and peak speed of the quintic: at the midpoint s = 1/2, ṡ = 15/8 (per unit T),
  // s̈ = 0; the path is a straight line between the waypoints.
  MinimumJerkTrajectory traj({{0.0, {0, 0, 0}}, {4.0, {2, -4, 4}}});
  const Eigen::Vector3d delta(2, -4, 4);
  const ReferenceSample mid = traj.Evaluate(2.0);
  EXPECT_LT((mid.position - 0.5 * delta).norm(), 1e-15);
  EXPECT_LT((mid.velocity - 15.0 / 8.0 / 4.0 * delta).norm(), 1e-14);
  EXPECT_LT(mid.acceleration.norm(), 1e-14);
  // Peak acceleration at τ = 1/2 − √3/6 is 10√3/3 |Δ|/T².
  const double tau = 0.5 - std::sqrt(3.0) / 6.0;
  EXPECT_NEAR(traj.Evaluate(4.0 * tau).acceleration.norm(),
              10.0 * std::sqrt(3.0) / 3.0 * delta.norm() / 16.0, 1e-12);
  for (double t = 0.1; t < 4.0; t += 0.1) {
    const Eigen::Vector3d p = traj.Evaluate(t).position;
    EXPECT_LT(p.cross(delta).norm(), 1e-12);  // on the line
  }
}

TEST(MinimumJerkTrajectoryTest, RejectsBadWaypoints) {
  EXPECT_THROW(MinimumJerkTrajectory({}), std::invalid_argument);
  EXPECT_THROW(MinimumJerkTrajectory({{1.0, {0, 0, 0}}, {1.0, {1, 0, 0}}}), std::invalid_argument);
  EXPECT_THROW(MinimumJerkTrajectory({{0.0, {0, std::nan(""), 0}}}), std::invalid_argument);
  MinimumJerkTrajectory single({{2.0, {1, 2, 3}}});
  EXPECT_EQ(single.Evaluate(5.0).position, Eigen::Vector3d(1, 2, 3));
}

TEST(TrajectorySystemTest, OutputIsReferenceAtContextTimeWithoutFeedthrough) {
  HelixTrajectory traj;
  ASSERT_EQ(traj.num_input_ports(), 0);
  const OutputPort& port = traj.GetOutputPort("reference");
  EXPECT_EQ(port.size(), 9);
  EXPECT_FALSE(port.direct_feedthrough());
  auto context = traj.CreateDefaultContext();
  context->SetTime(2.5);
  const Eigen::VectorXd& ref = port.Eval(*context);
  const ReferenceSample s = traj.Evaluate(2.5);
  EXPECT_EQ(ref.segment<3>(Trajectory::kPosition), s.position);
  EXPECT_EQ(ref.segment<3>(Trajectory::kVelocity), s.velocity);
  EXPECT_EQ(ref.segment<3>(Trajectory::kAcceleration), s.acceleration);
  context->SetTime(3.0);
  EXPECT_EQ(port.Eval(*context).segment<3>(0), traj.Evaluate(3.0).position);
}

}  // namespace
}  // namespace slung
