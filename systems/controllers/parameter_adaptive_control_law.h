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

/// Everything one evaluation of the position control law produces.
struct PositionControlOutput {
  double thrust = 0.0;                                             // f = |F_d|, N (eq. 43)
  Eigen::Matrix3d desired_attitude = Eigen::Matrix3d::Identity();  // R_d (eq. 52)
  Eigen::Vector3d force = Eigen::Vector3d::Zero();                 // F_d, N (eq. 50)
  Eigen::Vector3d u_q = Eigen::Vector3d::Zero();                   // eq. 67, m/s²
  Eigen::Vector2d u_l = Eigen::Vector2d::Zero();                   // eq. 68, rad/s²
  Eigen::Vector4d swing = Eigen::Vector4d::Zero();                 // (α, β, α̇, β̇)
  PositionGains gains;                                             // at max(m̂, 0)
};

/// The parameter-adaptive position and swing control law (eq. 50–52, 67–68), as a pure,
/// allocation-free function of the plant state, the reference and the mass estimate m̂:
///
///   e_p = p_q − p_d,  γ = (α, β) from n = p1 (eq. 2),
///   u_q = −K_pq(m̂) e_p − K_dq(m̂) ė_p,   u_L = −K_pL(m̂) γ − K_dL(m̂) γ̇,
///   ω_q = m̂ L |ṗ1|² /(m_q + m̂) p1 − G − p̈_d               (eq. 40, corrected centripetal term),
///   F_d = (m_q I + m̂ p1 p1ᵀ)(−ω_q + u_q + L [cβ p2, p3] u_L)  (eq. 50–51),
///   b3d = F_d/|F_d|, b2d = b3d × b1d /|·|, b1d' = b2d × b3d, R_d = [b1d' b2d b3d], f = |F_d|,
///
/// with p2 = [0, cα, −sα], p3 = [−cβ, −sβ sα, −sβ cα]. (m_q I + m̂ p1 p1ᵀ) is the exact inverse of
/// g_q (eq. 39) with m̂ in place of m_p, so with m̂ = m_p and R = R_d the closed loop is exactly
/// ë_p = u_q + L[cβp2, p3]u_L and eq. (54). m̂ is clamped to ≥ 0 (for the schedule and g_q⁻¹).
///
/// Degenerate cases, handled so the output stays finite: |F_d| → 0 (free fall commanded) gives
/// b3d = e3; F_d parallel to b1d uses the coordinate axis least aligned with F_d as heading; a
/// horizontal cable (cβ → 0, outside Assumption 2) clamps cβ at 1e-9 in α̇.
class ParameterAdaptiveControlLaw {
 public:
  using StateVector = Eigen::Matrix<double, SlungLoadState::kSize, 1>;

  /// Throws std::invalid_argument unless m_q, L, g are positive and b1d is nonzero.
  ParameterAdaptiveControlLaw(const ControllerModel& model, const GainSchedule& schedule);
  ParameterAdaptiveControlLaw(const ParameterAdaptiveControlLaw& other);
  ParameterAdaptiveControlLaw& operator=(const ParameterAdaptiveControlLaw&) = delete;

  void Compute(const StateVector& state, const ReferenceSample& reference, double mass_estimate,
               PositionControlOutput* out) const;

  /// Swing angles and rates from the cable direction and its rate (β = asin n_x,
  /// α = atan2(−n_y, −n_z), α̇ = −p2·ṅ / cβ, β̇ = −p3·ṅ).
  static Eigen::Vector4d SwingFromCable(const Eigen::Vector3d& n, const Eigen::Vector3d& n_dot);

  /// R_d of eq. (52) from a desired force and heading.
  static Eigen::Matrix3d DesiredAttitude(const Eigen::Vector3d& force,
                                         const Eigen::Vector3d& heading);

  const ControllerModel& model() const { return model_; }
  const GainSchedule& schedule() const { return *schedule_; }

 private:
  ControllerModel model_;
  std::unique_ptr<GainSchedule> schedule_;
};

}  // namespace slung
