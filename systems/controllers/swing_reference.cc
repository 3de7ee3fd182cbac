#include "systems/controllers/swing_reference.h"

#include <cmath>

namespace slung {

Eigen::Vector2d EquilibriumSwing(const Eigen::Vector3d& acceleration, double gravity) {
  const Eigen::Vector3d specific_force = acceleration + Eigen::Vector3d(0.0, 0.0, gravity);
  if (!(specific_force.z() > 0.0)) return Eigen::Vector2d::Zero();
  const double alpha = std::atan2(specific_force.y(), specific_force.z());
  const double beta = std::asin(-specific_force.x() / specific_force.norm());
  return Eigen::Vector2d(alpha, beta);
}

}  // namespace slung
