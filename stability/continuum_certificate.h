#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "stability/interval.h"
#include "stability/interval_polynomial.h"
#include "systems/controllers/gain_schedule.h"

namespace slung {

/// Settings of a continuum certificate (SI).
struct ContinuumOptions {
  double mass_min = 0.0;      ///< kg
  double mass_max = 1.5;      ///< kg, ≥ mass_min
  double cable_length = 1.0;  ///< L, m
  double gravity = 9.81;      ///< g, m/s²
  double margin = 0.0;        ///< σ ≥ 0, 1/s: every root of A2 must have Re λ < −σ
  /// Width (kg) to which a failing band is bracketed.
  double band_resolution = 1e-6;
};

/// A sub-interval of payload mass.
struct MassBand {
  double lo = 0.0;      ///< kg
  double hi = 0.0;      ///< kg
  bool proven = false;  ///< the condition is ≤ 0 at some mass of the band (proven)
};

/// One Routh–Hurwitz condition of the σ-shifted characteristic polynomials over the interval.
struct ContinuumCondition {
  std::string name;        ///< as in RouthHurwitzConditions ("x-beta: a3*a2 - a1", …)
  std::string expression;  ///< in the shifted coefficients b_i
  /// min over [mass_min, mass_max] lies in [minimum.lo, minimum.hi] (proven).
  Interval minimum;
  double argmin_mass = 0.0;  ///< a mass where the condition is ≤ minimum.hi (proven)
  bool pass = false;         ///< minimum.lo > 0: the condition is > 0 at every mass (proven)
  /// Where the condition is not proven > 0 (empty when pass), merged over pieces.
  std::vector<MassBand> failing_bands;
};

/// The continuum certificate of a gain schedule over a mass interval.
struct ContinuumCertificate {
  std::string schedule;
  std::string schedule_type;  ///< "paper", "knots (linear)", "knots (monotone cubic)"
  ContinuumOptions options;
  /// The pieces [m_k, m_{k+1}] on which every gain is one polynomial in m.
  std::vector<std::pair<double, double>> pieces;
  std::vector<ContinuumCondition> conditions;  ///< 14: x–β, y–α (6 each), z (2)
  bool pass = false;                           ///< every condition passes
};

/// The 14 Routh–Hurwitz conditions of A2 (eq. 70), written for λ = μ − σ so that they hold iff
/// every eigenvalue has Re λ < −σ, as IntervalPolynomials in the local variable s ∈ [0, 1] of
/// one piece m = lo + (hi − lo)s, given enclosures of the gains as polynomials in s.
/// `gains` are [kpq(3), kdq(3), kpl(2), kdl(2)] in ToVector order (k_m unused).
std::vector<IntervalPolynomial> ShiftedHurwitzConditions(
    const std::vector<IntervalPolynomial>& gains, double cable_length, double gravity,
    double margin);

/// The gains of `schedule` on the piece [lo, hi] (which must lie inside one polynomial piece of
/// the schedule) as enclosures of polynomials in s, m = lo + (hi − lo)s: Table 2's affine form
/// with its printed coefficients (0.6 and 16/5 as exact rationals), the straight lines of a
/// linear knot schedule, or the cubic Hermite pieces of a monotone cubic one (its stored knot
/// values and slopes). Throws std::invalid_argument for another schedule type.
std::vector<IntervalPolynomial> PieceGainPolynomials(const GainSchedule& schedule, double lo,
                                                     double hi);

/// The pieces [m_k, m_{k+1}] of [lo, hi] on which every gain of `schedule` is one polynomial
/// in m (cut at the knots of a KnotGainSchedule; one piece for Table 2).
std::vector<std::pair<double, double>> SchedulePieces(const GainSchedule& schedule, double lo,
                                                      double hi);

/// Proves each condition positive on every piece (BoundMinimum, NonPositiveBands) and merges
/// the results over the pieces. Throws std::invalid_argument for bad options (reversed range,
/// negative or non-finite values, σ < 0) or an unsupported schedule type.
ContinuumCertificate CertifyContinuum(const GainSchedule& schedule,
                                      const ContinuumOptions& options);

/// Parses a mass interval "a:b" (kg, 0 <= a <= b). Throws std::invalid_argument naming the
/// problem (bad number, a < 0, b < a).
std::pair<double, double> ParseMassInterval(std::string_view spec);

/// The human-readable section printed by `slung verify --continuum`.
std::string FormatContinuumText(const ContinuumCertificate& certificate);

/// {"interval", "margin", "schedule_type", "pieces", "pass", "conditions": [{name, expression,
/// minimum: {lower, upper, mass}, pass, failing_bands: [{lo, hi, proven}]}]}.
nlohmann::json ContinuumToJson(const ContinuumCertificate& certificate);

}  // namespace slung
