#pragma once

#include <memory>

#include "config/scenario.h"
#include "systems/controllers/position_controller.h"
#include "systems/framework/diagram.h"
#include "systems/plant/quadrotor_slung_load_plant.h"
#include "systems/primitives/vector_log_sink.h"

namespace slung {

/// The closed-loop diagram of a scenario, with handles to the blocks callers look into.
struct ClosedLoop {
  std::unique_ptr<Diagram> diagram;
  const QuadrotorSlungLoadPlant* plant = nullptr;
  const PositionController* position_controller = nullptr;
  const LeafSystem* mass_estimator = nullptr;
  const LeafSystem* rotors = nullptr;                 // null with ideal actuators
  const LeafSystem* disturbance_estimator = nullptr;  // disturbance_adaptive only
  const VectorLogSink* logger = nullptr;              // null when built without logging
};

/// What a flight's logger records every scenario.log_period seconds.
enum class FlightLog {
  kNone,     ///< no logger
  kMetrics,  ///< the channels ComputeRunMetrics reads (MetricLogChannels): sweeps, design
  kFull,     ///< every trajectory.csv channel (FlightLogChannels)
};

/// Assembles trajectory → position controller (+ mass estimator) → attitude controller →
/// [rotors] → plant, with the drag disturbance on the quadrotor [relative to the wind, and on
/// the payload], as described by `scenario`
/// (docs/architecture.md has the block diagram). With `log`, a VectorLogSink records the
/// trajectory.csv channels every scenario.log_period seconds.
ClosedLoop BuildClosedLoop(const Scenario& scenario, bool log = true);
/// The same with the logger `log` asks for.
ClosedLoop BuildClosedLoop(const Scenario& scenario, FlightLog log);

/// The plant's initial 19-vector for `scenario`.
Eigen::VectorXd InitialPlantState(const Scenario& scenario);

}  // namespace slung
