#pragma once

#include <Eigen/Dense>
#include <string>

#include "systems/framework/leaf_system.h"

namespace slung {

/// Desired position, velocity and acceleration of the quadrotor at one instant (p_d, ṗ_d, p̈_d
/// of eq. 35–40), inertial frame, z up, SI units.
struct ReferenceSample {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
};

/// A desired trajectory as a source block: a function of time only.
///
/// Output "reference" (9: p_d [m], ṗ_d [m/s], p̈_d [m/s²]), no direct feedthrough (there are no
/// inputs). Subclasses implement Evaluate(t), which must not allocate.
class Trajectory : public LeafSystem {
 public:
  /// Layout of the "reference" vector.
  static constexpr int kPosition = 0;
  static constexpr int kVelocity = 3;
  static constexpr int kAcceleration = 6;
  static constexpr int kSize = 9;

  virtual ReferenceSample Evaluate(double t) const = 0;

 protected:
  explicit Trajectory(std::string name);

 private:
  void CalcReference(const Context& context, Eigen::VectorXd* reference) const;
};

}  // namespace slung
