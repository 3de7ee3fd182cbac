#pragma once

#include <Eigen/Dense>
#include <cmath>

#include "systems/plant/slung_load_parameters.h"
#include "systems/plant/slung_load_state.h"

namespace slung {

/// The applied inputs of the quadrotor + payload plant, SI units.
struct SlungLoadInput {
  double thrust = 0.0;                                        ///< f, N, along the body z axis
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();           ///< τ, N·m, body frame
  Eigen::Vector3d force_quadrotor = Eigen::Vector3d::Zero();  ///< F_q, N, inertial, on the quad
  Eigen::Vector3d force_payload = Eigen::Vector3d::Zero();    ///< F_l, N, inertial, on the payload
};

/// Everything one evaluation of the equations of motion produces.
struct SlungLoadEvaluation {
  Eigen::Matrix<double, SlungLoadState::kSize, 1> derivative;  ///< dx/dt, layout SlungLoadState
  Eigen::Vector3d quadrotor_acceleration;                      ///< p̈_q, m/s²
  Eigen::Vector3d payload_acceleration;                        ///< p̈_l, m/s²
  double tension;  ///< T, N (negative: the cable would slacken)
};

/// Newton–Euler equations of a quadrotor carrying a point mass on a taut massless cable.
///
/// With n the unit cable vector (paper's p1) and T the cable tension (docs/model.md):
///   (m_q I + m_p n nᵀ) p̈_q = f R e3 + F_q − m_q g e3 + n (m_p L |ṅ|² − m_p g n_z + n·F_l),
///   T = m_p (L |ṅ|² − g n_z − n·p̈_q) + n·F_l,
///   m_p p̈_l = −T n − m_p g e3 + F_l,   n̈ = (I − n nᵀ)(p̈_l − p̈_q)/L − |ṅ|² n,
///   q̇ = ½ q ⊗ (0, Ω),   J Ω̇ = τ − Ω × J Ω   (paper eqs. 4–7, 14–15 in Cartesian form).
/// The state layout is SlungLoadState; n and q are normalised and ṅ projected onto the tangent
/// plane of S² before use, so integration drift off the constraint manifold cannot change the
/// physics. Valid for any cable direction (no singularity at a horizontal cable).
///
/// Pure and allocation-free: all types are fixed-size.
class SlungLoadDynamics {
 public:
  using StateVector = Eigen::Matrix<double, SlungLoadState::kSize, 1>;
  /// (α, β, α̇, β̇): the paper's swing angles (eq. 2) and their rates, rad and rad/s.
  using SwingVector = Eigen::Vector4d;

  /// Validates `parameters` (std::invalid_argument on failure).
  explicit SlungLoadDynamics(const SlungLoadParameters& parameters);

  const SlungLoadParameters& parameters() const { return parameters_; }

  /// Evaluates the equations of motion at `x` under `u`.
  void Evaluate(const StateVector& x, const SlungLoadInput& u, SlungLoadEvaluation* result) const {
    Evaluate(parameters_, x, u, result);
  }
  StateVector Derivative(const StateVector& x, const SlungLoadInput& u) const {
    SlungLoadEvaluation result;
    Evaluate(parameters_, x, u, &result);
    return result.derivative;
  }
  /// Total mechanical energy: translational + rotational kinetic, plus gravity potential
  /// (zero at z = 0), J.
  double TotalEnergy(const StateVector& x) const { return TotalEnergy(parameters_, x); }

  /// The hot path, for callers that hold (already validated) parameters per context.
  static inline void Evaluate(const SlungLoadParameters& parameters, const StateVector& x,
                              const SlungLoadInput& u, SlungLoadEvaluation* result);
  static double TotalEnergy(const SlungLoadParameters& parameters, const StateVector& x);

  /// Ω̇ = J⁻¹ (τ − Ω × J Ω) (eq. 15), J = diag(`inertia_diagonal`), rad/s².
  static Eigen::Vector3d AngularAcceleration(const Eigen::Vector3d& inertia_diagonal,
                                             const Eigen::Vector3d& omega,
                                             const Eigen::Vector3d& torque) {
    const Eigen::Vector3d j_omega = inertia_diagonal.cwiseProduct(omega);
    return (torque - omega.cross(j_omega)).cwiseQuotient(inertia_diagonal);
  }

  /// Attitude rows of dx/dt: q̇ = ½ q ⊗ (0, Ω), J Ω̇ = τ − Ω × J Ω (q normalised).
  static inline void AttitudeDerivative(const SlungLoadParameters& parameters,
                                        const Eigen::Vector4d& q, const Eigen::Vector3d& omega,
                                        const Eigen::Vector3d& torque, StateVector* dx);

  /// Kinetic plus gravity potential energy of `x` as it stands (no normalisation; the cable
  /// slots hold s = (p_l − p_q)/L and ṡ, taut or slack), J.
  static double MechanicalEnergy(const SlungLoadParameters& parameters, const StateVector& x);

  /// Rotation matrix (body to inertial) of the quaternion (w, x, y, z), normalised first.
  static inline Eigen::Matrix3d RotationMatrix(const Eigen::Vector4d& quaternion_wxyz);

  /// Returns `x` with n and the quaternion normalised and ṅ projected onto the tangent plane.
  static StateVector Normalized(const StateVector& x);

  /// Swing angles from the cable direction: β = asin n_x, α = atan2(−n_y, −n_z),
  /// β̇ = −p3·ṅ (= ṅ_x / cos β), α̇ = (n_z ṅ_y − n_y ṅ_z)/(n_y² + n_z²). At a horizontal cable
  /// (cos β = 0) α is undefined; α = atan2(0, 0) = 0 and α̇ = 0 are returned there.
  static SwingVector SwingFromCable(const Eigen::Vector3d& n, const Eigen::Vector3d& n_dot);

  /// The inverse: n = [sβ, −cβ sα, −cβ cα] (eq. 2), ṅ = −cβ α̇ p2 − β̇ p3.
  static void CableFromSwing(const SwingVector& swing, Eigen::Vector3d* n, Eigen::Vector3d* n_dot);

  /// A full state from quadrotor position/velocity, swing angles and rates, attitude
  /// (quaternion w, x, y, z) and body rates.
  static StateVector MakeState(const Eigen::Vector3d& position, const Eigen::Vector3d& velocity,
                               const SwingVector& swing,
                               const Eigen::Vector4d& quaternion_wxyz = Eigen::Vector4d(1, 0, 0, 0),
                               const Eigen::Vector3d& angular_velocity = Eigen::Vector3d::Zero());

 private:
  SlungLoadParameters parameters_;
};

inline Eigen::Matrix3d SlungLoadDynamics::RotationMatrix(const Eigen::Vector4d& quaternion_wxyz) {
  const Eigen::Vector4d q = quaternion_wxyz / quaternion_wxyz.norm();
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  Eigen::Matrix3d r;
  r << 1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),  //
      2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),   //
      2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y);
  return r;
}

inline void SlungLoadDynamics::AttitudeDerivative(const SlungLoadParameters& parameters,
                                                  const Eigen::Vector4d& q,
                                                  const Eigen::Vector3d& omega,
                                                  const Eigen::Vector3d& torque, StateVector* dx) {
  const Eigen::Vector3d qv = q.tail<3>();
  (*dx)[SlungLoadState::kQuaternion] = -0.5 * qv.dot(omega);
  dx->segment<3>(SlungLoadState::kQuaternion + 1) = 0.5 * (q[0] * omega + qv.cross(omega));
  dx->segment<3>(SlungLoadState::kAngularVelocity) =
      AngularAcceleration(parameters.inertia_diagonal, omega, torque);
}

inline void SlungLoadDynamics::Evaluate(const SlungLoadParameters& parameters, const StateVector& x,
                                        const SlungLoadInput& u, SlungLoadEvaluation* result) {
  using Eigen::Vector3d;
  using Eigen::Vector4d;
  const double mq = parameters.quadrotor_mass;
  const double mp = parameters.payload_mass;
  const double length = parameters.cable_length;
  const double g = parameters.gravity;
  const Vector3d e3 = Vector3d::UnitZ();

  const Vector3d v = x.segment<3>(SlungLoadState::kVelocity);
  const Vector3d n_raw = x.segment<3>(SlungLoadState::kCableDirection);
  const Vector3d n = n_raw / n_raw.norm();
  const Vector3d n_dot_raw = x.segment<3>(SlungLoadState::kCableRate);
  const Vector3d n_dot = n_dot_raw - n.dot(n_dot_raw) * n;
  const Vector4d q_raw = x.segment<4>(SlungLoadState::kQuaternion);
  const Vector4d q = q_raw / q_raw.norm();
  const Vector3d omega = x.segment<3>(SlungLoadState::kAngularVelocity);

  const Vector3d thrust_force = u.thrust * RotationMatrix(q).col(2);
  const double n_dot_sq = n_dot.squaredNorm();

  // Translational dynamics: eliminate T from the two Newton equations with the constraint
  // n·n̈ = −|ṅ|², then invert (m_q I + m_p n nᵀ) by Sherman–Morrison.
  const Vector3d rhs = thrust_force + u.force_quadrotor - mq * g * e3 +
                       n * (mp * length * n_dot_sq - mp * g * n.z() + n.dot(u.force_payload));
  const Vector3d accel_q = (rhs - (mp / (mq + mp)) * n.dot(rhs) * n) / mq;
  const double tension =
      mp * (length * n_dot_sq - g * n.z() - n.dot(accel_q)) + n.dot(u.force_payload);
  const Vector3d accel_l = (u.force_payload - tension * n) / mp - g * e3;
  // Only the tangential part of the relative acceleration moves n; its normal part is fixed by
  // the constraint. Writing it this way keeps n·n̈ = −|ṅ|² exact in floating point.
  const Vector3d relative = accel_l - accel_q;
  const Vector3d n_ddot = (relative - n.dot(relative) * n) / length - n_dot_sq * n;

  StateVector& dx = result->derivative;
  dx.segment<3>(SlungLoadState::kPosition) = v;
  dx.segment<3>(SlungLoadState::kVelocity) = accel_q;
  dx.segment<3>(SlungLoadState::kCableDirection) = n_dot;
  dx.segment<3>(SlungLoadState::kCableRate) = n_ddot;
  AttitudeDerivative(parameters, q, omega, u.torque, &dx);
  result->quadrotor_acceleration = accel_q;
  result->payload_acceleration = accel_l;
  result->tension = tension;
}

}  // namespace slung
