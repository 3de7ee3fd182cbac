#pragma once

#include <string>

#include "systems/trajectories/trajectory.h"

namespace slung {

/// A constant desired position (the paper's trajectory 1, Sec. IV-A: p_d = [1, 1, 1] m) with
/// zero desired velocity and acceleration. Output "reference"(9).
class SetPointTrajectory final : public Trajectory {
 public:
  explicit SetPointTrajectory(const Eigen::Vector3d& position, std::string name = "trajectory");

  ReferenceSample Evaluate(double t) const override;
  const Eigen::Vector3d& position() const { return position_; }

 private:
  Eigen::Vector3d position_;
};

}  // namespace slung
