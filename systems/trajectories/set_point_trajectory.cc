#include "systems/trajectories/set_point_trajectory.h"

#include <stdexcept>

namespace slung {

SetPointTrajectory::SetPointTrajectory(const Eigen::Vector3d& position, std::string name)
    : Trajectory(std::move(name)), position_(position) {
  if (!position_.allFinite())
    throw std::invalid_argument("SetPointTrajectory: position not finite");
}

ReferenceSample SetPointTrajectory::Evaluate(double) const {
  ReferenceSample s;
  s.position = position_;
  return s;
}

}  // namespace slung
