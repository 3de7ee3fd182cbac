#pragma once

#include <Eigen/Dense>

namespace slung {

/// The desired swing γ_d = (α_d, β_d) of the swing loop (eq. 68) in
/// DisturbanceAdaptiveControlLaw (docs/disturbance.md §10).
enum class SwingReference {
  kZero,          ///< γ_d = 0: the cable held vertical, as printed in (68)
  kAcceleration,  ///< γ_d = EquilibriumSwing(p̈_d): the cable along the needed specific force
};

/// The swing at which a payload accelerating with `acceleration` (p̈_d, m/s², z up) hangs in
/// equilibrium below its suspension point: the cable n = p1 along −(p̈_d + g e3), so
///
///   β_d = asin(−p̈_x / |p̈_d + g e3|),   α_d = atan2(p̈_y, g + p̈_z)
///
/// in the convention p1 = [sβ, −cβ sα, −cβ cα] (eq. 2). It is the zero of the term
/// (1/L)[p2ᵀ/cβ; p3ᵀ](g e3 + p̈_d) by which the reference drives the swing in (54). Returns zero
/// while g + p̈_z ≤ 0 (the reference falls at least as fast as the payload could; no hanging
/// equilibrium). Allocation-free.
Eigen::Vector2d EquilibriumSwing(const Eigen::Vector3d& acceleration, double gravity);

}  // namespace slung
