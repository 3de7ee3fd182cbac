#pragma once

#include <string>
#include <vector>

#include "systems/trajectories/trajectory.h"

namespace slung {

/// A position the trajectory passes at rest at a given time.
struct Waypoint {
  double time = 0.0;                                   // s
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // m
};

/// Rest-to-rest minimum-jerk segments through waypoints (Flash & Hogan's quintic): between
/// waypoints i and i+1, with T = t_{i+1} − t_i and τ = (t − t_i)/T,
///   p_d = p_i + (p_{i+1} − p_i) s(τ),  s = 10τ³ − 15τ⁴ + 6τ⁵,
/// which minimises ∫|d³p/dt³|² with zero velocity and acceleration at both ends. Before the
/// first waypoint the trajectory holds the first position, after the last the last one.
/// Output "reference"(9). Evaluate is allocation-free (binary search over the waypoints).
class MinimumJerkTrajectory final : public Trajectory {
 public:
  /// Throws std::invalid_argument unless there is at least one waypoint, with finite values and
  /// strictly increasing times.
  explicit MinimumJerkTrajectory(std::vector<Waypoint> waypoints, std::string name = "trajectory");

  ReferenceSample Evaluate(double t) const override;
  const std::vector<Waypoint>& waypoints() const { return waypoints_; }

 private:
  std::vector<Waypoint> waypoints_;
};

}  // namespace slung
