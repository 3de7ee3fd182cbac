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
  /// Makes room in the log of `root_context` for every sample up to `end_time` (s), so that a
  /// flight's log grows without reallocating: memory is the log itself, whatever its length.
  void ReserveLog(const Context& root_context, double end_time) const;
  /// Moves the log out of `root_context` (no copy), leaving it empty.
  TimeSeries TakeLog(const Context& root_context) const;
  double period() const { return period_; }

 private:
  void Record(const Context& context) const;
  const Context& LogContext(const Context& root_context) const;
  TimeSeries& MutableLog(const Context& root_context) const;
  double period_;
};

}  // namespace slung
