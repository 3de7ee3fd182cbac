#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "stability/closed_loop_matrix.h"
#include "systems/controllers/gain_schedule.h"

namespace slung {

/// One Routh–Hurwitz inequality `value > 0`, evaluated for a particular gain set.
struct StabilityCondition {
  std::string name;        ///< e.g. "x-beta: a3*a2 - a1"
  std::string expression;  ///< the same in gains (docs/stability.md), for reports
  double value = 0.0;
  /// Sum of the magnitudes of the terms that make up `value` (0 for a single coefficient).
  double scale = 0.0;
  /// value > kConditionTolerance · scale. Strict, and a determinant that cancels to rounding
  /// counts as zero: that is a root on the imaginary axis (e.g. an undamped swing), which must
  /// fail whichever way the rounding falls.
  bool pass = false;
};

/// Relative size below which a Hurwitz determinant is treated as zero.
inline constexpr double kConditionTolerance = 1e-12;

/// Coefficients of the monic cubic λ³ + a2 λ² + a1 λ + a0.
struct CubicCoefficients {
  double a2 = 0.0;
  double a1 = 0.0;
  double a0 = 0.0;
};

/// Hurwitz conditions of λ⁴ + a3λ³ + a2λ² + a1λ + a0: a3, a2, a1, a0 > 0, a3a2 − a1 > 0,
/// a3a2a1 − a1² − a3²a0 > 0. Names are prefixed with `block` ("x-beta: a0", ...).
std::vector<StabilityCondition> QuarticHurwitzConditions(const QuarticCoefficients& c,
                                                         std::string_view block);

/// Hurwitz conditions of λ³ + a2λ² + a1λ + a0: a2, a1, a0 > 0, a2a1 − a0 > 0.
std::vector<StabilityCondition> CubicHurwitzConditions(const CubicCoefficients& c,
                                                       std::string_view block);

/// Hurwitz conditions of λ² + a1λ + a0: a1 > 0, a0 > 0.
std::vector<StabilityCondition> QuadraticHurwitzConditions(const QuadraticCoefficients& c,
                                                           std::string_view block);

/// All Routh–Hurwitz conditions of A2 (replacing the garbled eqs. 77–80): the x–β and y–α
/// quartics and the z quadratic, 14 conditions in all. A2 is Hurwitz iff all pass. In gains
/// (per swing block, w = g/L; docs/stability.md):
///   a3 = k_d + k_dL, a2 = k_p + k_pL + w, a1 = w k_d, a0 = w k_p,
///   a3a2 − a1 = (k_d + k_dL)(k_p + k_pL) + w k_dL,
///   a3a2a1 − a1² − a3²a0 = w [(k_d + k_dL)(k_d k_pL − k_dL k_p) + w k_d k_dL].
std::vector<StabilityCondition> RouthHurwitzConditions(const PositionGains& gains,
                                                       double cable_length, double gravity);

/// True when every condition passes (and the list is non-empty).
bool AllConditionsPass(const std::vector<StabilityCondition>& conditions);

}  // namespace slung
