#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "systems/framework/context.h"
#include "systems/framework/diagram.h"
#include "systems/plant/quadrotor_slung_load_plant.h"

namespace slung {

/// What the cable did during a flight: every mode change (taut ↔ slack) at its event time,
/// the peak tension over all integrator steps and events (not only log samples) and when it
/// occurred, and the plant's impact record. Fed by the Simulator's monitor (Record).
class CableEventLog {
 public:
  struct ModeChange {
    double time;                              ///< s
    QuadrotorSlungLoadPlant::CableMode mode;  ///< the mode from then on
  };

  CableEventLog(const Diagram& diagram, const QuadrotorSlungLoadPlant& plant);

  /// Called with the root context after every step and event.
  void Record(const Context& root);

  const std::vector<ModeChange>& mode_changes() const { return changes_; }
  double peak_tension() const { return peak_tension_; }
  double peak_tension_time() const { return peak_time_; }
  /// Number of slack intervals and their total length up to `end_time`, s.
  int slack_intervals() const;
  double slack_time(double end_time) const;

  /// The "cable" object of summary.json, with the plant's impacts read from `root`.
  nlohmann::json ToJson(const Context& root, double end_time) const;

 private:
  const Diagram& diagram_;
  const QuadrotorSlungLoadPlant& plant_;
  QuadrotorSlungLoadPlant::CableMode mode_ = QuadrotorSlungLoadPlant::CableMode::kTaut;
  bool started_ = false;
  std::vector<ModeChange> changes_;
  double peak_tension_ = 0.0;
  double peak_time_ = 0.0;
};

}  // namespace slung
