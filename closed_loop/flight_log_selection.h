#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "systems/framework/time_series.h"

namespace slung {

/// The columns of a full flight log (trajectory.csv's) that summary.json and the flight's
/// warnings read, collected from the pieces of a streamed flight (RunScenarioStreamed): x, y, z,
/// alpha, beta, thrust, m_hat, x_d, y_d, z_d (MetricLogChannels') and tau_x, tau_y, tau_z. Same
/// values at the same instants, so MakeSummary and FlightWarnings give what they give on the
/// full log, with memory for 13 columns instead of every channel.
class FlightLogSelection {
 public:
  /// Room for the samples of a flight of `duration` seconds logged every `period` seconds.
  FlightLogSelection(double duration, double period);

  /// The selected labels, in the order of the collected log.
  static const std::vector<std::string>& Labels();

  /// Appends the selected columns of every sample of `piece` (a full log's columns; the first
  /// piece fixes where they are).
  void Add(const TimeSeries& piece);
  /// The samples collected so far, moved out.
  TimeSeries Take();

 private:
  TimeSeries log_;
  std::vector<int> columns_;  // in the pieces, per selected label
  Eigen::VectorXd row_;
};

}  // namespace slung
