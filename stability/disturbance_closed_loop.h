#pragma once

#include <Eigen/Dense>
#include <vector>

#include "stability/augmented_closed_loop.h"
#include "stability/routh_hurwitz.h"
#include "systems/controllers/gain_schedule.h"
#include "systems/estimators/disturbance_estimator.h"

namespace slung {

/// Layout of the disturbance-adaptive loop's linear state: q2 of eq. (70), then m̂ − m_p, then
/// the disturbance estimate δ̂ (docs/disturbance.md §5).
struct DisturbanceLoopState {
  static constexpr int kMassError = ClosedLoopState::kSize;  // 10
  static constexpr int kDisturbance = 11;                    // δ̂_x, δ̂_y, δ̂_z
  static constexpr int kSize = 14;
};

using Matrix14d = Eigen::Matrix<double, DisturbanceLoopState::kSize, DisturbanceLoopState::kSize>;

/// The 14×14 linearisation of the disturbance-adaptive closed loop at its equilibrium in calm
/// air (e_p = 0, γ = 0, m̂ = m_p, δ̂ = 0): AugmentedClosedLoopMatrix (sign-corrected (69))
/// bordered by δ̂, which enters wherever u_q does with the opposite sign,
///   ë_p = u_q − δ̂ + L E u_L (+ (g/M)(m̂ − m_p) e_z),   γ̈ = u_L − (g/L) γ + (1/L) Eᵀ (u_q − δ̂),
///   dδ̂/dt = −C u_q − Σ δ̂,   C = diag(rate), Σ = diag(leakage).
Matrix14d DisturbanceAdaptiveClosedLoopMatrix(const PositionGains& gains, double payload_mass,
                                              const LinearModelParameters& model,
                                              const DisturbanceEstimatorParameters& estimator);

/// det(λI − A) of one horizontal block (e, ė, θ, θ̇, δ̂) of that matrix, highest power first
/// (6 coefficients, monic), in closed form (docs/disturbance.md §5):
///   (λ + σ) λ² S(λ) + (k + dλ)(λ + σ + c)(λ² + w),   S(λ) = λ² + d_L λ + k_L + w,  w = g/L.
Eigen::VectorXd HorizontalDisturbanceCharacteristicPolynomial(const SwingBlockGains& gains,
                                                              double cable_length, double gravity,
                                                              double rate, double leakage);

/// det(λI − A) of the vertical block (e_z, ė_z, m̂ − m_p, δ̂_z), highest power first (5, monic):
///   λ⁴ + (σ + k_d)λ³ + (k_p + k_d(σ + a + c))λ² + (k_p(σ + a + c) + k_d a σ)λ + k_p a σ,
/// a = k_m g/(m_q + m_p). With σ = 0 the constant term vanishes: the zero eigenvalue of the
/// direction a vertical force and a mass error share.
Eigen::VectorXd VerticalDisturbanceCharacteristicPolynomial(const PositionGains& gains,
                                                            double payload_mass,
                                                            const LinearModelParameters& model,
                                                            double rate, double leakage);

/// Hurwitz conditions of a monic polynomial given highest power first: every coefficient
/// a_i > 0 and the Hurwitz determinants Δ_2 … Δ_{n−1} > 0 (Liénard–Chipart: together these
/// are equivalent to all roots in the open left half-plane). Names are prefixed with `block`.
std::vector<StabilityCondition> PolynomialHurwitzConditions(const Eigen::VectorXd& coefficients,
                                                            std::string_view block);

/// All conditions of the disturbance-adaptive loop: the x–β and y–α quintics and the vertical
/// quartic. The loop is Hurwitz iff all pass.
std::vector<StabilityCondition> DisturbanceAdaptiveConditions(
    const PositionGains& gains, double payload_mass, const LinearModelParameters& model,
    const DisturbanceEstimatorParameters& estimator);

}  // namespace slung
