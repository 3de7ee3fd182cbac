#include "closed_loop/cable_event_log.h"

namespace slung {

using CableMode = QuadrotorSlungLoadPlant::CableMode;

CableEventLog::CableEventLog(const Diagram& diagram, const QuadrotorSlungLoadPlant& plant)
    : diagram_(diagram), plant_(plant) {}

void CableEventLog::Record(const Context& root) {
  const Context& c = diagram_.GetSubsystemContext(plant_, root);
  const CableMode mode = plant_.mode(c);
  const double t = root.get_time();
  if (!started_) {
    started_ = true;
    if (mode != CableMode::kTaut) changes_.push_back({t, mode});
  } else if (mode != mode_) {
    changes_.push_back({t, mode});
  }
  mode_ = mode;
  const double tension = plant_.tension_output().Eval(c)[0];
  if (tension > peak_tension_) {
    peak_tension_ = tension;
    peak_time_ = t;
  }
}

namespace {

// The cable is slack in the air and on the ground alike.
bool Slack(CableMode mode) {
  return mode == CableMode::kSlack || mode == CableMode::kOnGroundSlack;
}

const char* ModeName(CableMode mode) {
  switch (mode) {
    case CableMode::kTaut:
      return "taut";
    case CableMode::kSlack:
      return "slack";
    case CableMode::kOnGroundSlack:
      return "on_ground_slack";
    case CableMode::kOnGroundTaut:
      return "on_ground_taut";
  }
  return "unknown";
}

}  // namespace

int CableEventLog::slack_intervals() const {
  int n = 0;
  bool slack = false;
  for (const ModeChange& m : changes_) {
    n += Slack(m.mode) && !slack;
    slack = Slack(m.mode);
  }
  return n;
}

double CableEventLog::slack_time(double end_time) const {
  double total = 0.0, since = 0.0;
  bool slack = false;
  for (const ModeChange& m : changes_) {
    if (Slack(m.mode) && !slack) since = m.time;
    if (!Slack(m.mode) && slack) total += m.time - since;
    slack = Slack(m.mode);
  }
  if (slack) total += end_time - since;
  return total;
}

nlohmann::json CableEventLog::ToJson(const Context& root, double end_time) const {
  const Context& c = diagram_.GetSubsystemContext(plant_, root);
  nlohmann::json changes = nlohmann::json::array();
  for (const ModeChange& m : changes_) {
    changes.push_back({{"time", m.time}, {"mode", ModeName(m.mode)}});
  }
  return {{"mode_changes", changes},
          {"slack_intervals", slack_intervals()},
          {"slack_time", slack_time(end_time)},
          {"peak_tension", peak_tension_},
          {"peak_tension_time", peak_time_},
          {"impacts", plant_.impacts(c)},
          {"impact_energy", plant_.dissipated_energy(c)}};
}

}  // namespace slung
