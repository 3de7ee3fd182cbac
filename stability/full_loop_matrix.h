#pragma once

#include <Eigen/Dense>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "systems/controllers/gain_schedule.h"

namespace slung {

/// The plant as it is and the model the controller assumes (SI).
struct FullLoopParameters {
  double quadrotor_mass = 1.008;          ///< true m_q, kg
  double assumed_quadrotor_mass = 1.008;  ///< m̂_q in the controller's g_q⁻¹, kg
  double payload_mass = 0.5;              ///< m_p, kg (the estimate equals it)
  double cable_length = 1.0;              ///< true L, m
  double assumed_cable_length = 1.0;      ///< L̂ in the controller's L E u_L, m
  double gravity = 9.81;
  Eigen::Vector3d inertia_diagonal = Eigen::Vector3d(11.9e-3, 11.9e-3, 20.8e-3);  ///< J, kg·m²
  double attitude_frequency = 30.0;  ///< ω_att of AttitudeGains::FromBandwidth, rad/s
  double attitude_damping = 0.9;     ///< ζ_att
};

/// Size of the full hover loop's local state z = (e_p, ė_p, α, β, α̇, β̇, δθ, Ω).
inline constexpr int kFullLoopSize = 16;

/// The hover linearisation of the loop with the attitude dynamics (docs/stability.md §9) and
/// a model mismatch (§13): the controller's desired force
///   F_d = (m̂_q I + m_p n nᵀ)(g e_3 + u_q + L̂ E u_L),
/// the tilt δθ_d = (−F_dy, F_dx, 0)/f toward it, J δθ̈ = K_R(δθ_d − δθ) − K_Ω δθ̇ (eq. 24);
/// the plant with the true m_q, L: m_q p̈_h = F_h + m_p g n_h, F_h = f (δθ_y, −δθ_x),
/// f = (m_q + m_p) g, n_h = (β, −α), γ̈ = (1/L) Eᵀ p̈_q − (g/L) γ, and
/// ë_z = ((m̂_q + m_p)/(m_q + m_p)) u_z about the offset hover the mass error causes.
/// With L̂ = L, m̂_q = m_q it equals the hand-derived model the diagram's linearisation is
/// checked against.
Eigen::MatrixXd FullHoverLoopMatrix(const PositionGains& gains, const FullLoopParameters& p);

/// The same loop with a perfect attitude loop (R = R_d), on A2's state (e_p, ė_p, γ, γ̇):
/// p̈_h = (m̂_q/m_q)(u_q + L̂ E u_L)_h + (m_p/m_q)(g − g_h) n_h, g_h = g (m_q + m_p)/(m̂_q + m_p)
/// (the controller cancels the cable pull with the thrust of its offset hover),
/// γ̈ = (1/L) Eᵀ p̈_q − (g/L) γ, ë_z scaled as above.
/// With L̂ = L, m̂_q = m_q it is A2 (ClosedLoopMatrix).
Eigen::MatrixXd MismatchedClosedLoopMatrix(const PositionGains& gains, const FullLoopParameters& p);

/// The smallest attitude natural frequency (rad/s, at p.attitude_damping) above which the
/// full loop has spectral abscissa ≤ −σ on the whole scan 1…`max_frequency` (log grid of 400,
/// then bisection of the last crossing to 0.1 %); NaN when even `max_frequency` fails.
double MinimumAttitudeBandwidth(const PositionGains& gains, FullLoopParameters p, double margin,
                                double max_frequency = 3000.0);

/// The interval of true values of a parameter around the nominal one over which the loop keeps
/// spectral abscissa ≤ −σ (log scan over [nominal/10, 10·nominal], edges bisected to 0.1 %);
/// an edge at the scan's end is reported as that end. NaN, NaN when the nominal fails.
struct ToleratedRange {
  double lo = 0.0;
  double hi = 0.0;
  bool lo_open = false;  ///< still stable at nominal/10
  bool hi_open = false;  ///< still stable at 10·nominal
};
ToleratedRange CableLengthRange(const PositionGains& gains, const FullLoopParameters& p,
                                double margin);
ToleratedRange QuadrotorMassRange(const PositionGains& gains, const FullLoopParameters& p,
                                  double margin);

/// `slung verify --model-uncertainty`: per mass of the grid.
struct UncertaintyRow {
  double payload_mass = 0.0;
  double abscissa = 0.0;                ///< of the full loop at the nominal model, 1/s
  double min_attitude_frequency = 0.0;  ///< MinimumAttitudeBandwidth
  ToleratedRange cable_length;          ///< true L the schedule tolerates (controller keeps L̂)
  ToleratedRange quadrotor_mass;        ///< true m_q (controller keeps m̂_q)
};
std::vector<UncertaintyRow> ModelUncertainty(const GainSchedule& schedule,
                                             const std::vector<double>& masses,
                                             const FullLoopParameters& nominal, double margin);
std::string FormatUncertaintyText(const std::vector<UncertaintyRow>& rows,
                                  const FullLoopParameters& nominal, double margin);
nlohmann::json UncertaintyToJson(const std::vector<UncertaintyRow>& rows,
                                 const FullLoopParameters& nominal, double margin);

}  // namespace slung
