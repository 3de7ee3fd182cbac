#pragma once

#include <Eigen/Dense>

#include "systems/plant/slung_load_dynamics.h"

namespace slung {

/// The slack phase and the snatch of a cable that can go slack (docs/model.md, "Slack cable").
///
/// One state layout serves both modes: the SlungLoadState slots [6,9) and [9,12) hold
/// s = (p_l − p_q)/L, the payload's position relative to the vehicle in cable lengths, and ṡ.
/// Taut: |s| = 1 and s·ṡ = 0 (SlungLoadDynamics, s is the paper's p1). Slack: |s| <= 1, and
/// both bodies fly freely:
///   m_q p̈_q = f R e3 + F_q − m_q g e3,   m_p p̈_l = F_l − m_p g e3,   s̈ = (p̈_l − p̈_q)/L,
/// with the attitude equations unchanged. When |s| reaches 1 with the bodies separating, the
/// cable gives both an impulse along n = s/|s|, equal and opposite, that turns the radial
/// relative speed v_r = L n·ṡ into −e v_r: J = (1 + e) μ v_r with μ = m_q m_p/(m_q + m_p); it
/// conserves linear momentum and takes out ΔE = ½ μ (1 − e²) v_r².
///
/// Pure and allocation-free.
class HybridCable {
 public:
  using StateVector = SlungLoadDynamics::StateVector;

  /// What an impact did.
  struct Impact {
    double radial_speed;       ///< v_r before, m/s (> 0: separating)
    double impulse;            ///< J, N·s, along n on the vehicle, −n on the payload
    double dissipated_energy;  ///< ΔE, J
  };

  /// Equations of motion with a slack cable; tension 0.
  static inline void EvaluateSlack(const SlungLoadParameters& parameters, const StateVector& x,
                                   const SlungLoadInput& u, SlungLoadEvaluation* result);

  /// Equations of motion with the payload resting on the ground (fixed, held by friction): the
  /// vehicle flies freely (slack) or on a taut tether to the payload (`taut`, |s| = 1):
  ///   T = m_q L |ṡ|² − n·(f R e3 + F_q − m_q g e3),   m_q p̈_q = f R e3 + F_q − m_q g e3 + T n,
  /// and s̈ = −p̈_q/L; tension T (0 slack), payload acceleration 0.
  static inline void EvaluateGrounded(const SlungLoadParameters& parameters, const StateVector& x,
                                      const SlungLoadInput& u, bool taut,
                                      SlungLoadEvaluation* result);
  /// The ground's normal force on a resting payload under tension `tension` along n (s
  /// normalised) and the external force `force_payload`: N = m_p g + T n_z − F_l,z, N.
  static double NormalForce(const SlungLoadParameters& parameters, const StateVector& x,
                            double tension, const Eigen::Vector3d& force_payload) {
    const double n_z = x[SlungLoadState::kCableDirection + 2] /
                       x.segment<3>(SlungLoadState::kCableDirection).norm();
    return parameters.payload_mass * parameters.gravity + tension * n_z - force_payload.z();
  }

  /// |s|² (1 when the cable is exactly at full length).
  static double RelativeDistanceSquared(const StateVector& x) {
    return x.segment<3>(SlungLoadState::kCableDirection).squaredNorm();
  }

  /// Applies the impact with restitution `restitution` to `x` (slot ṡ only: the vehicle's and
  /// payload's velocities change as described above; the vehicle's velocity is in `x` too).
  static Impact ApplyImpact(const SlungLoadParameters& parameters, double restitution,
                            StateVector* x);

  /// The state of a taut cable from a slack one at full length: s normalised, ṡ tangent.
  static StateVector ToTaut(const StateVector& x) { return SlungLoadDynamics::Normalized(x); }

  /// The controllers' view of a slack state: n = s/|s| and ṅ = (I − n nᵀ) ṡ/|s|, the rest as
  /// Normalized (quaternion normalised). Equal to Normalized(x) for a taut state.
  static StateVector DirectionView(const StateVector& x);
};

inline void HybridCable::EvaluateSlack(const SlungLoadParameters& parameters, const StateVector& x,
                                       const SlungLoadInput& u, SlungLoadEvaluation* result) {
  using Eigen::Vector3d;
  const double mq = parameters.quadrotor_mass;
  const double mp = parameters.payload_mass;
  const Vector3d e3 = Vector3d::UnitZ();
  const Eigen::Vector4d q = x.segment<4>(SlungLoadState::kQuaternion).normalized();
  const Vector3d thrust_force = u.thrust * SlungLoadDynamics::RotationMatrix(q).col(2);
  const Vector3d accel_q = (thrust_force + u.force_quadrotor) / mq - parameters.gravity * e3;
  const Vector3d accel_l = u.force_payload / mp - parameters.gravity * e3;
  StateVector& dx = result->derivative;
  dx.segment<3>(SlungLoadState::kPosition) = x.segment<3>(SlungLoadState::kVelocity);
  dx.segment<3>(SlungLoadState::kVelocity) = accel_q;
  dx.segment<3>(SlungLoadState::kCableDirection) = x.segment<3>(SlungLoadState::kCableRate);
  dx.segment<3>(SlungLoadState::kCableRate) = (accel_l - accel_q) / parameters.cable_length;
  SlungLoadDynamics::AttitudeDerivative(
      parameters, q, x.segment<3>(SlungLoadState::kAngularVelocity), u.torque, &dx);
  result->quadrotor_acceleration = accel_q;
  result->payload_acceleration = accel_l;
  result->tension = 0.0;
}

inline void HybridCable::EvaluateGrounded(const SlungLoadParameters& parameters,
                                          const StateVector& x, const SlungLoadInput& u, bool taut,
                                          SlungLoadEvaluation* result) {
  using Eigen::Vector3d;
  const double mq = parameters.quadrotor_mass;
  const Eigen::Vector4d q = x.segment<4>(SlungLoadState::kQuaternion).normalized();
  const Vector3d force = u.thrust * SlungLoadDynamics::RotationMatrix(q).col(2) +
                         u.force_quadrotor - mq * parameters.gravity * Vector3d::UnitZ();
  double tension = 0.0;
  Vector3d accel_q = force / mq;
  if (taut) {
    const Vector3d n = x.segment<3>(SlungLoadState::kCableDirection).normalized();
    const Vector3d s_dot = x.segment<3>(SlungLoadState::kCableRate);
    tension = mq * parameters.cable_length * s_dot.squaredNorm() - n.dot(force);
    accel_q += (tension / mq) * n;
  }
  StateVector& dx = result->derivative;
  dx.segment<3>(SlungLoadState::kPosition) = x.segment<3>(SlungLoadState::kVelocity);
  dx.segment<3>(SlungLoadState::kVelocity) = accel_q;
  dx.segment<3>(SlungLoadState::kCableDirection) = x.segment<3>(SlungLoadState::kCableRate);
  dx.segment<3>(SlungLoadState::kCableRate) = -accel_q / parameters.cable_length;
  SlungLoadDynamics::AttitudeDerivative(
      parameters, q, x.segment<3>(SlungLoadState::kAngularVelocity), u.torque, &dx);
  result->quadrotor_acceleration = accel_q;
  result->payload_acceleration.setZero();
  result->tension = tension;
}

}  // namespace slung
