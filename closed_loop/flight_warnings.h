#pragma once

#include <string>
#include <vector>

#include "systems/framework/time_series.h"

namespace slung {

/// When a flight that completed still deserves a look (docs/outputs.md, "Warnings").
struct FlightWarningLimits {
  /// Diverging: max_t ‖e_p(t)‖ > ‖e_p(0)‖ + max_error_growth, m.
  double max_error_growth = 1.0;
  /// Far from the reference at the end: ‖e_p(T)‖ > max_final_error, m.
  double max_final_error = 1.0;
};

/// The warnings of a flight log with columns x, y, z, x_d, y_d, z_d (trajectory.csv), one
/// sentence each with the measured value and the limit; empty when the flight tracked. The
/// growth limit is that of `slung capacity`'s completion criteria (campaigns/payload_capacity.h);
/// the final one is looser than its 0.1 m, so that a steady wind's offset (0.57 m at the end of
/// examples/scenarios/gusty-wind.yaml) is not reported as a failure.
std::vector<std::string> FlightWarnings(const TimeSeries& log,
                                        const FlightWarningLimits& limits = {});

}  // namespace slung
