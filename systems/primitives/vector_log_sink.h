#pragma once

#include <string>
#include <vector>

#include "systems/framework/leaf_system.h"
#include "systems/framework/time_series.h"

namespace slung {

/// Records its input every `period` seconds (t = k * period, including t = 0) into a
/// TimeSeries held in the context, for analysis/ to read. Ports: input "u".
class VectorLogSink final : public LeafSystem {
 public:
  VectorLogSink(int size, double period, std::vector<std::string> labels = {},
                std::string name = "logger");

  /// The samples recorded so far in `context` (the sink's own context).
  const TimeSeries& GetLog(const Context& context) const;
  /// Same, from the root context of a diagram that contains this sink.
  const TimeSeries& FindLog(const Context& root_context) const;
  double period() const { return period_; }

 private:
  void Record(const Context& context) const;
  double period_;
};

}  // namespace slung
