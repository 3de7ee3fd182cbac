#pragma once

#include <string>
#include <vector>

#include "systems/framework/leaf_system.h"

namespace slung {

/// The trajectory.csv channels that ComputeRunMetrics reads (position, swing angles, thrust,
/// mass estimate and the reference position), with the same labels and values as
/// FlightLogChannels, for flights whose log only feeds metrics (sweeps, the design's flights):
/// a log instant then evaluates neither the attitude controller nor the other channels.
///
/// Inputs: "state"(19, the plant's), "swing"(4), "thrust"(1, commanded), "mass_estimate"(1),
/// "reference"(9). Output "channels" (direct feedthrough), labelled by ChannelLabels().
class MetricLogChannels final : public LeafSystem {
 public:
  MetricLogChannels();
  /// x, y, z, alpha, beta, thrust, m_hat, x_d, y_d, z_d.
  static const std::vector<std::string>& ChannelLabels();

 private:
  void CalcChannels(const Context& context, Eigen::VectorXd* out) const;
};

}  // namespace slung
