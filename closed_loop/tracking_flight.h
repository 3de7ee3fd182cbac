#pragma once

#include "closed_loop/scenario_runner.h"
#include "config/scenario.h"
#include "systems/framework/time_series.h"

namespace slung {

/// A flight with, beside its log, what the position controller asked for at the log instants.
struct TrackingFlight {
  FlightResult result;  ///< result.log: the trajectory.csv channels
  /// At the log times: "attitude_error" (angle of R_dᵀR, rad) and "x_c", "y_c", "z_c" (the
  /// reference the position controller follows: the shaped one for the SMC), m.
  TimeSeries tracking;
};

/// Flies `scenario` for scenario.duration, stopping at every log instant (k · log_period) to
/// sample the position controller's desired attitude and reference. Throws
/// std::invalid_argument for a scenario with payload changes (use RunScenario), SimulationError
/// on a numerical or physical failure.
TrackingFlight RunTrackingFlight(const Scenario& scenario);

}  // namespace slung
