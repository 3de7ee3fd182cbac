#pragma once

#include <memory>

#include "systems/controllers/gain_schedule.h"
#include "systems/controllers/position_control_law.h"

namespace slung {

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
class ParameterAdaptiveControlLaw final : public PositionControlLaw {
 public:
  /// Throws std::invalid_argument unless m_q, L, g are positive and b1d is nonzero.
  ParameterAdaptiveControlLaw(const ControllerModel& model, const GainSchedule& schedule);
  ParameterAdaptiveControlLaw(const ParameterAdaptiveControlLaw& other);
  ParameterAdaptiveControlLaw& operator=(const ParameterAdaptiveControlLaw&) = delete;

  /// Fills thrust, desired_attitude, force, u_q, u_l, swing and gains.
  void Compute(const StateVector& state, const ReferenceSample& reference, double mass_estimate,
               PositionControlOutput* out) const override;
  std::unique_ptr<PositionControlLaw> Clone() const override;

  const GainSchedule& schedule() const { return *schedule_; }

 private:
  std::unique_ptr<GainSchedule> schedule_;
};

}  // namespace slung
