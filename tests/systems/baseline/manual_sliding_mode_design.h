// A hand-picked sliding-mode design shared by the baseline's tests.
#pragma once

#include <Eigen/Dense>

#include "systems/baseline/sliding_mode_design.h"

namespace slung {
namespace test {

constexpr double kSmcGravity = 9.81;
constexpr double kSmcCableLength = 1.0;

inline SlidingModeDesign ManualDesign() {
  SlidingModeDesign d;
  d.position_bandwidth = 0.8;
  d.swing_frequency = 2.5;
  d.swing_damping = 0.3;
  d.horizontal_reaching_rate = 3.0;
  d.vertical_bandwidth = 1.5;
  d.vertical_reaching_rate = 5.0;
  d.switching_gain = Eigen::Vector3d(1.0, 1.2, 5.0);
  return d;
}

}  // namespace test
}  // namespace slung
