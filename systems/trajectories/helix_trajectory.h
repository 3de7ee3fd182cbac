#pragma once

#include <string>

#include "systems/trajectories/trajectory.h"

namespace slung {

/// Parameters of HelixTrajectory; the defaults are the paper's trajectory 2 (Sec. IV-B).
struct HelixParameters {
  double radius = 1.0;                               // m
  double angular_rate = 0.3;                         // rad/s
  double climb_rate = 0.3;                           // m/s
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // axis point at t = 0, m
};

/// A climbing helix about a vertical axis:
///   p_d(t) = c + [r cos ωt, r sin ωt, v_z t],
///   ṗ_d = [−rω sin ωt, rω cos ωt, v_z],  p̈_d = [−rω² cos ωt, −rω² sin ωt, 0].
/// With the defaults, p_d = [cos 0.3t, sin 0.3t, 0.3t] m. Output "reference"(9).
class HelixTrajectory final : public Trajectory {
 public:
  explicit HelixTrajectory(const HelixParameters& parameters = {}, std::string name = "trajectory");

  ReferenceSample Evaluate(double t) const override;
  const HelixParameters& parameters() const { return parameters_; }

 private:
  HelixParameters parameters_;
};

}  // namespace slung
