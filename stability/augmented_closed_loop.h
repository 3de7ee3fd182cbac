#pragma once

#include <Eigen/Dense>
#include <vector>

#include "stability/closed_loop_matrix.h"
#include "stability/routh_hurwitz.h"
#include "systems/controllers/gain_schedule.h"

namespace slung {

/// Sign of the mass-estimator law: printed (69) ṁ_es = −k_m u_q(3), corrected +k_m u_q(3).
enum class EstimatorSign { kPrinted, kCorrected };

/// −1 for kPrinted, +1 for kCorrected.
double EstimatorSignValue(EstimatorSign sign);

/// The physical numbers the augmented and mass-error linearisations need (SI).
struct LinearModelParameters {
  double quadrotor_mass = 1.008;  ///< m_q, kg
  double cable_length = 1.0;      ///< L, m
  double gravity = 9.81;          ///< g, m/s²
};

using Matrix11d = Eigen::Matrix<double, 11, 11>;

/// The z loop with the mass estimate as a state, on (e_z, ė_z, m̂ − m_p), M = m_q + m_p:
///   ë_z = u_qz + (g/M)(m̂ − m_p),   d(m̂ − m_p)/dt = ±k_m u_qz,   u_qz = −k_pz e_z − k_dz ė_z,
/// the linearisation at m̂ = m_p of ë_z = ((m_q + m̂)/M)(g + u_qz) − g (thrust from the
/// controller's (m_q I + m̂ n nᵀ) at a vertical cable). Units m, m/s, kg.
Eigen::Matrix3d VerticalEstimatorMatrix(const PositionGains& gains, double payload_mass,
                                        const LinearModelParameters& model, EstimatorSign sign);

/// det(λI − A) of VerticalEstimatorMatrix: λ³ + k_dz λ² + (k_pz + c k_dz) λ + c k_pz with
/// c = ±k_m g / M. The printed sign makes a0 < 0 (a real root > 0) for any k_m, k_pz > 0.
CubicCoefficients VerticalEstimatorCharacteristicPolynomial(const PositionGains& gains,
                                                            double payload_mass,
                                                            const LinearModelParameters& model,
                                                            EstimatorSign sign);

/// The 11×11 linearisation of the adaptive closed loop on (q2, m̂ − m_p) at its only
/// equilibrium (e_p = 0, γ = 0, m̂ = m_p): A2 bordered by the column (g/M) on ë_z and the row
/// ±k_m (−k_pz, −k_dz) on (e_z, ė_z). The schedule's slope dK/dm̂ multiplies the errors, which
/// are zero there, so only the gains at m_p appear (`gains` = schedule at m_p).
Matrix11d AugmentedClosedLoopMatrix(const PositionGains& gains, double payload_mass,
                                    const LinearModelParameters& model, EstimatorSign sign);

/// The linear closed loop on q2 when the controller's mass estimate m̂ is wrong and frozen:
/// its g_q⁻¹ = m_q I + m̂ n nᵀ and gains K(m̂) (`gains_at_estimate`), the plant's true m_p.
/// Linearised about the offset hover (e_z* = MassErrorVerticalOffset, γ = 0):
///   ë_p = (I + δ e_z e_zᵀ) u_q + L E u_L + s E γ,   γ̈ = u_L − (a/L) γ + (1/L) Eᵀ u_q,
///   δ = (m̂ − m_p)/(m_q + m_p),  a = g (m_q + m_p)/(m_q + m̂),  s = δ a.
/// With m̂ = m_p it is ClosedLoopMatrix.
Matrix10d MassErrorClosedLoopMatrix(const PositionGains& gains_at_estimate, double payload_mass,
                                    double estimated_payload_mass,
                                    const LinearModelParameters& model);

/// The x–β (sign −1) or y–α (sign +1) block of MassErrorClosedLoopMatrix as a SwingBlock
/// (swing stiffness a/L, extra coupling s).
Eigen::Matrix4d MassErrorSwingBlock(const SwingBlockGains& gains, double sign, double payload_mass,
                                    double estimated_payload_mass,
                                    const LinearModelParameters& model);

/// det(λI − A) of MassErrorSwingBlock: λ⁴ + (k_d + k_dL)λ³ + (k_p + k_pL + a/L)λ² + (g/L)k_dλ
/// + (g/L)k_p (a1, a0 keep g/L because (a/L) + s/L = g/L); docs/stability.md gives its
/// Hurwitz determinant Δ3 = (g/L)[(k_d + k_dL)(k_d k_pL − k_dL k_p) + (a/L) k_d k_dL +
/// k_d² (a/L − g/L)].
QuarticCoefficients MassErrorSwingCharacteristicPolynomial(const SwingBlockGains& gains,
                                                           double payload_mass,
                                                           double estimated_payload_mass,
                                                           const LinearModelParameters& model);

/// The steady altitude error with a frozen wrong estimate: e_z* = g (m̂ − m_p)/((m_q + m̂) k_pz)
/// (positive: too much thrust). m.
double MassErrorVerticalOffset(const PositionGains& gains_at_estimate, double payload_mass,
                               double estimated_payload_mass, const LinearModelParameters& model);

/// One point of a mass-error sweep.
struct MassErrorPoint {
  double estimate = 0.0;           ///< m̂, kg
  double spectral_abscissa = 0.0;  ///< of MassErrorClosedLoopMatrix, 1/s
  double abscissa_shift = 0.0;     ///< minus that of A2 at the true mass, 1/s
  double swing_stiffness = 0.0;    ///< a/L, 1/s²
  double vertical_offset = 0.0;    ///< e_z*, m
  Eigen::VectorXcd eigenvalues;    ///< 10 eigenvalues, 1/s
};

/// The closed loop at true payload mass m_p for each frozen estimate in `estimates`, with the
/// gains the schedule gives at the estimate.
std::vector<MassErrorPoint> MassErrorSweep(const GainSchedule& schedule, double payload_mass,
                                           const std::vector<double>& estimates,
                                           const LinearModelParameters& model);

}  // namespace slung
