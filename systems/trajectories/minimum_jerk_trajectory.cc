#include "systems/trajectories/minimum_jerk_trajectory.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace slung {

MinimumJerkTrajectory::MinimumJerkTrajectory(std::vector<Waypoint> waypoints, std::string name)
    : Trajectory(std::move(name)), waypoints_(std::move(waypoints)) {
  if (waypoints_.empty()) {
    throw std::invalid_argument("MinimumJerkTrajectory: at least one waypoint required");
  }
  for (size_t i = 0; i < waypoints_.size(); ++i) {
    const Waypoint& w = waypoints_[i];
    if (!std::isfinite(w.time) || !w.position.allFinite()) {
      throw std::invalid_argument("MinimumJerkTrajectory: waypoint " + std::to_string(i) +
                                  " is not finite");
    }
    if (i > 0 && !(w.time > waypoints_[i - 1].time)) {
      throw std::invalid_argument(
          "MinimumJerkTrajectory: waypoint times must be strictly "
          "increasing (waypoint " +
          std::to_string(i) + ")");
    }
  }
}

ReferenceSample MinimumJerkTrajectory::Evaluate(double t) const {
  ReferenceSample out;
  if (!(t > waypoints_.front().time)) {
    out.position = waypoints_.front().position;
    return out;
  }
  if (t >= waypoints_.back().time) {
    out.position = waypoints_.back().position;
    return out;
  }
  const auto it = std::upper_bound(waypoints_.begin(), waypoints_.end(), t,
                                   [](double time, const Waypoint& w) { return time < w.time; });
  const Waypoint& b = *it;
  const Waypoint& a = *(it - 1);
  const double duration = b.time - a.time;
  const double tau = (t - a.time) / duration;
  const double tau2 = tau * tau;
  const double tau3 = tau2 * tau;
  // s = 10τ³ − 15τ⁴ + 6τ⁵ and its τ-derivatives, written in factored form.
  const double s = tau3 * (10.0 + tau * (-15.0 + 6.0 * tau));
  const double ds = 30.0 * tau2 * (1.0 - tau) * (1.0 - tau);
  const double dds = 60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau);
  const Eigen::Vector3d delta = b.position - a.position;
  out.position = a.position + s * delta;
  out.velocity = (ds / duration) * delta;
  out.acceleration = (dds / (duration * duration)) * delta;
  return out;
}

}  // namespace slung
