#pragma once

#include <string>
#include <vector>

#include "systems/framework/leaf_system.h"

namespace slung {

/// Gathers the signals of a closed-loop flight into the row layout of trajectory.csv
/// (without the time column), for a VectorLogSink.
///
/// Inputs: "state"(19), "swing"(4), "payload"(6), "tension"(1), "thrust"(1), "torque"(3),
/// "force_quadrotor"(3), "mass_estimate"(1), "reference"(9), "thrust_produced"(1: what reaches
/// the plant), "rotor_saturated"(1: 0/1), "wind"(3, m/s), "measured_state"(19: what the
/// controllers are given; its swing is logged as alpha_seen … beta_dot_seen), "mode"(1: the
/// plant's CableMode, 0 taut, 1 slack), and with `disturbance_estimate` also
/// "disturbance_estimate"(3, m/s²: δ̂ of the disturbance-adaptive controller), logged last so
/// that the other controllers' files keep their columns. Output "channels" (direct
/// feedthrough), labelled by ChannelLabels().
class FlightLogChannels final : public LeafSystem {
 public:
  explicit FlightLogChannels(bool disturbance_estimate = false);
  /// x, y, z, vx, …, x_d, y_d, z_d: the CSV header after "t" (with `disturbance_estimate`,
  /// d_hat_x, d_hat_y, d_hat_z at the end).
  static const std::vector<std::string>& ChannelLabels(bool disturbance_estimate = false);

 private:
  void CalcChannels(const Context& context, Eigen::VectorXd* out) const;

  int disturbance_port_ = -1;
};

}  // namespace slung
