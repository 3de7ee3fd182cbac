#include "campaigns/recovery_flight.h"

#include <cmath>
#include <stdexcept>

#include "closed_loop/scenario_runner.h"
#include "systems/simulation/simulation_error.h"

namespace slung {

Scenario RecoveryScenario(const Scenario& base, const Eigen::VectorXd& z,
                          const RecoveryCriteria& criteria) {
  if (base.trajectory.type != TrajectorySpec::Type::kSetPoint) {
    throw std::invalid_argument("RecoveryScenario: the base scenario must hold a set point");
  }
  if (z.size() != 10) throw std::invalid_argument("RecoveryScenario: z must have 10 entries");
  Scenario s = base;
  s.initial_position = base.trajectory.set_point + z.segment<3>(0);
  s.initial_velocity = z.segment<3>(3);
  s.initial_swing = z.segment<2>(6);
  s.initial_swing_rate = z.segment<2>(8);
  s.initial_quaternion = Eigen::Vector4d(1, 0, 0, 0);
  s.initial_body_rates.setZero();
  s.duration = criteria.duration;
  return s;
}

bool RecoversFrom(const Scenario& base, const Eigen::VectorXd& z,
                  const RecoveryCriteria& criteria) {
  const Scenario s = RecoveryScenario(base, z, criteria);
  if (!(std::abs(s.initial_swing.y()) < 1.5) || !z.allFinite()) return false;
  FlightResult result;
  try {
    result = RunScenario(s, FlightLog::kMetrics);
  } catch (const SimulationError&) {
    return false;
  }
  const TimeSeries& log = result.log;
  if (log.empty() || log.time(log.size() - 1) < criteria.duration - 1e-9) return false;
  const int x = log.ColumnIndex("x"), alpha = log.ColumnIndex("alpha");
  const int beta = log.ColumnIndex("beta");
  for (int k = log.size() - 1; k >= 0 && log.time(k) >= criteria.duration - criteria.window; --k) {
    const Eigen::Vector3d p(log.value(k, x), log.value(k, x + 1), log.value(k, x + 2));
    if (!((p - base.trajectory.set_point).norm() <= criteria.position_tolerance)) return false;
    if (!(std::abs(log.value(k, alpha)) <= criteria.swing_tolerance)) return false;
    if (!(std::abs(log.value(k, beta)) <= criteria.swing_tolerance)) return false;
  }
  return true;
}

}  // namespace slung
