#include "systems/trajectories/helix_trajectory.h"

#include <cmath>
#include <stdexcept>

namespace slung {

HelixTrajectory::HelixTrajectory(const HelixParameters& parameters, std::string name)
    : Trajectory(std::move(name)), parameters_(parameters) {
  if (!std::isfinite(parameters_.radius) || !std::isfinite(parameters_.angular_rate) ||
      !std::isfinite(parameters_.climb_rate) || !parameters_.center.allFinite()) {
    throw std::invalid_argument("HelixTrajectory: parameters must be finite");
  }
}

ReferenceSample HelixTrajectory::Evaluate(double t) const {
  const double r = parameters_.radius;
  const double w = parameters_.angular_rate;
  const double c = std::cos(w * t);
  const double s = std::sin(w * t);
  ReferenceSample out;
  out.position = parameters_.center + Eigen::Vector3d(r * c, r * s, parameters_.climb_rate * t);
  out.velocity = Eigen::Vector3d(-r * w * s, r * w * c, parameters_.climb_rate);
  out.acceleration = Eigen::Vector3d(-r * w * w * c, -r * w * w * s, 0.0);
  return out;
}

}  // namespace slung
