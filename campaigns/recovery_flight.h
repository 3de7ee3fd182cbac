#pragma once

#include <Eigen/Dense>

#include "config/scenario.h"

namespace slung {

/// When a flight from a perturbed hover counts as recovered.
struct RecoveryCriteria {
  double duration = 20.0;            ///< s flown
  double window = 2.0;               ///< s: the end of the flight that is checked
  double position_tolerance = 0.02;  ///< m: ‖p_q − p_d‖ over the window
  double swing_tolerance = 0.02;     ///< rad: |α| and |β| over the window
};

/// `base` (its set point p_d, vehicle, controller and estimator) started at the deviation
/// z = (e_p, ė_p, γ, γ̇) of A2's state (ClosedLoopState: position and velocity error in m and
/// m/s, swing angles α, β and their rates in rad and rad/s): p_q(0) = p_d + e_p, ṗ_q(0) = ė_p,
/// the attitude level and at rest, run for criteria.duration. `base` must have a set-point
/// trajectory (std::invalid_argument otherwise).
Scenario RecoveryScenario(const Scenario& base, const Eigen::VectorXd& z,
                          const RecoveryCriteria& criteria);

/// Whether the flight of RecoveryScenario recovers: it completes (no SimulationError) and over
/// the last `window` seconds the position error and both swing angles stay within tolerance.
/// A start with |β| ≥ 1.5 rad (the payload not below the vehicle, Assumption 2) does not.
/// Thread-safe (each call builds its own diagram).
bool RecoversFrom(const Scenario& base, const Eigen::VectorXd& z, const RecoveryCriteria& criteria);

}  // namespace slung
