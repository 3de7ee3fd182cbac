#pragma once

#include <Eigen/Dense>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "systems/controllers/gain_schedule.h"

namespace slung {

/// The symmetric disk margin of a SISO loop broken at its input: the largest α such that the
/// loop stays stable for every gain f in the disk D(α) = {(1 + δ α/2)/(1 − δ α/2) : |δ| < 1},
/// α = 1 / max_ω |S(jω) − T(jω)|/2 with S = 1/(1 + L), T = L/(1 + L) (Seiler, Packard, Gahinet,
/// "An introduction to disk margins", 2020). Gain and phase variations it guarantees at once:
/// gain in [(1 − α/2)/(1 + α/2), (1 + α/2)/(1 − α/2)] (upper ∞ when α ≥ 2), phase ±2 atan(α/2).
struct DiskMargin {
  double alpha = 0.0;
  double frequency = 0.0;      ///< ω where |S − T|/2 peaks, rad/s
  double gain_lower = 0.0;     ///< smallest tolerated loop-gain factor
  double gain_upper = 0.0;     ///< largest (∞ when alpha ≥ 2)
  double phase_degrees = 0.0;  ///< tolerated phase variation, ±degrees
};

/// The disk margin of L(s) = K (sI − A)⁻¹ B (negative feedback u = −Kx of ẋ = Ax + Bu), with
/// A − BK Hurwitz (otherwise α = 0). Frequency sweep 1e-3…1e3 rad/s (log, 4000 points), the peak
/// refined by golden section.
DiskMargin ComputeDiskMargin(const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                             const Eigen::RowVectorXd& k);

/// Per payload mass: the loop broken at the collective thrust (z: ë_z = v, v = −k_pz e_z −
/// k_dz ė_z) and at the horizontal acceleration command of each swing block (ë = v,
/// θ̈ = −(g/L)θ + (σ/L) v, v = −k e − d ė − σL(k_L θ + d_L θ̇)).
struct DiskMarginRow {
  double payload_mass = 0.0;
  DiskMargin thrust;
  DiskMargin x_acceleration;
  DiskMargin y_acceleration;
};
std::vector<DiskMarginRow> DiskMargins(const GainSchedule& schedule,
                                       const std::vector<double>& masses, double cable_length,
                                       double gravity);
std::string FormatDiskMarginText(const std::vector<DiskMarginRow>& rows);
nlohmann::json DiskMarginsToJson(const std::vector<DiskMarginRow>& rows);

}  // namespace slung
