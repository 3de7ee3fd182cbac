#include "closed_loop/flight_log_selection.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "closed_loop/metric_log_channels.h"

namespace slung {

FlightLogSelection::FlightLogSelection(double duration, double period)
    : log_(static_cast<int>(Labels().size()), Labels()) {
  if (!(period > 0.0) || !(duration >= 0.0)) {
    throw std::invalid_argument("FlightLogSelection: needs a positive period, duration >= 0");
  }
  const double samples = std::floor(duration / period) + 2.0;  // as VectorLogSink::ReserveLog
  if (samples <= std::numeric_limits<int>::max()) log_.Reserve(static_cast<int>(samples));
  row_.resize(static_cast<Eigen::Index>(Labels().size()));
}

const std::vector<std::string>& FlightLogSelection::Labels() {
  static const std::vector<std::string> labels = [] {
    std::vector<std::string> l = MetricLogChannels::ChannelLabels();
    for (const char* torque : {"tau_x", "tau_y", "tau_z"}) l.push_back(torque);
    return l;
  }();
  return labels;
}

void FlightLogSelection::Add(const TimeSeries& piece) {
  if (columns_.empty()) {
    const std::vector<std::string>& from = piece.labels();
    for (const std::string& label : Labels()) {
      const auto it = std::find(from.begin(), from.end(), label);
      if (it == from.end()) {
        throw std::invalid_argument("FlightLogSelection: the log has no column " + label);
      }
      columns_.push_back(static_cast<int>(it - from.begin()));
    }
  }
  for (int k = 0; k < piece.size(); ++k) {
    for (size_t c = 0; c < columns_.size(); ++c) {
      row_[static_cast<Eigen::Index>(c)] = piece.value(k, columns_[c]);
    }
    log_.Append(piece.time(k), row_);
  }
}

TimeSeries FlightLogSelection::Take() {
  TimeSeries taken = std::move(log_);
  log_ = TimeSeries(static_cast<int>(Labels().size()), Labels());
  return taken;
}

}  // namespace slung
