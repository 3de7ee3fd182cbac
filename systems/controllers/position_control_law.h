#pragma once

#include <Eigen/Dense>
#include <memory>

#include "systems/controllers/gain_schedule.h"
#include "systems/plant/slung_load_state.h"
#include "systems/trajectories/trajectory.h"

namespace slung {

/// What the position controller knows of the vehicle (all but the payload mass).
struct ControllerModel {
  double quadrotor_mass = 1.008;  // m_q, kg
  double cable_length = 1.0;      // L, m
  double gravity = 9.81;          // g, m/s²
  /// The desired heading direction b_1d of eq. (52) (Sec. IV: [1, 0, 0]).
  Eigen::Vector3d heading = Eigen::Vector3d::UnitX();
};

/// Everything one evaluation of a position control law produces. Entries a law does not
/// compute stay zero.
struct PositionControlOutput {
  double thrust = 0.0;                                             // f = |F_d|, N (eq. 43)
  Eigen::Matrix3d desired_attitude = Eigen::Matrix3d::Identity();  // R_d (eq. 52)
  Eigen::Vector3d force = Eigen::Vector3d::Zero();                 // F_d, N (eq. 50)
  Eigen::Vector3d u_q = Eigen::Vector3d::Zero();                   // commanded ë_p (eq. 67), m/s²
  Eigen::Vector2d u_l = Eigen::Vector2d::Zero();      // eq. 68, rad/s² (parameter-adaptive)
  Eigen::Vector4d swing = Eigen::Vector4d::Zero();    // (α, β, α̇, β̇)
  Eigen::Vector3d surface = Eigen::Vector3d::Zero();  // s, m/s (sliding mode)
  PositionGains gains;                                // at max(m̂, 0) (parameter-adaptive)
};

/// A position and swing control law: a pure, stateless, allocation-free function of the plant
/// state, the reference (p_d, ṗ_d, p̈_d) and the payload mass estimate m̂, giving the thrust f,
/// the desired attitude R_d, the force F_d and the commanded acceleration u_q that drives the
/// mass estimator (eq. 69). ParameterAdaptiveControlLaw is the paper's law,
/// SlidingModeControlLaw the baseline; PositionController runs either as a block.
class PositionControlLaw {
 public:
  using StateVector = Eigen::Matrix<double, SlungLoadState::kSize, 1>;

  virtual ~PositionControlLaw();

  virtual void Compute(const StateVector& state, const ReferenceSample& reference,
                       double mass_estimate, PositionControlOutput* out) const = 0;
  virtual std::unique_ptr<PositionControlLaw> Clone() const = 0;

  /// True for a law that cancels an estimated disturbance acceleration δ̂ (m/s²); its block
  /// then has the input "disturbance_estimate" (3).
  virtual bool uses_disturbance_estimate() const { return false; }
  /// Compute with the disturbance estimate δ̂; a law that does not use one ignores it.
  virtual void ComputeWithDisturbance(const StateVector& state, const ReferenceSample& reference,
                                      double mass_estimate,
                                      const Eigen::Vector3d& disturbance_estimate,
                                      PositionControlOutput* out) const {
    (void)disturbance_estimate;
    Compute(state, reference, mass_estimate, out);
  }

  const ControllerModel& model() const { return model_; }

  /// Swing angles and rates from the cable direction and its rate (β = asin n_x,
  /// α = atan2(−n_y, −n_z), α̇ = −p2·ṅ / cβ, β̇ = −p3·ṅ).
  static Eigen::Vector4d SwingFromCable(const Eigen::Vector3d& n, const Eigen::Vector3d& n_dot);

  /// R_d of eq. (52) from a desired force and heading.
  static Eigen::Matrix3d DesiredAttitude(const Eigen::Vector3d& force,
                                         const Eigen::Vector3d& heading);

 protected:
  /// Takes `model` with its heading normalised; throws std::invalid_argument, naming `law`,
  /// unless m_q, L and g are positive and finite and b1d is nonzero.
  PositionControlLaw(const ControllerModel& model, const char* law);
  PositionControlLaw(const PositionControlLaw&) = default;
  PositionControlLaw& operator=(const PositionControlLaw&) = delete;

  /// The quadrotor's position p and velocity v, the unit cable direction n and its rate ṅ
  /// with the component along n removed (integration drifts the state off |n| = 1).
  struct CableKinematics {
    Eigen::Vector3d p, v, n, n_dot;
  };
  static CableKinematics Kinematics(const StateVector& x);

  ControllerModel model_;
};

}  // namespace slung
