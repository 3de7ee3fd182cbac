#pragma once

#include <Eigen/Dense>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "stability/augmented_closed_loop.h"
#include "stability/lyapunov.h"
#include "stability/routh_hurwitz.h"
#include "systems/controllers/gain_schedule.h"
#include "systems/estimators/disturbance_estimator.h"

namespace slung {

/// Settings of a stability certificate (SI).
struct CertificateOptions {
  double cable_length = 1.0;      ///< L, m
  double gravity = 9.81;          ///< g, m/s²
  double margin = 0.0;            ///< σ ≥ 0: pass requires spectral abscissa ≤ −σ, 1/s
  double quadrotor_mass = 1.008;  ///< m_q, kg (the estimator loops)
  /// Certify the disturbance-adaptive loop instead of A2: the 14×14
  /// DisturbanceAdaptiveClosedLoopMatrix with `disturbance`'s rates and leakage, the Hurwitz
  /// conditions of its x–β, y–α quintics and vertical quartic, and its Lyapunov matrix.
  bool disturbance_adaptive = false;
  DisturbanceEstimatorParameters disturbance;
};

/// The certificate of A2 (eq. 70) at one payload mass.
struct MassCertificate {
  double payload_mass = 0.0;  ///< kg; the schedule is evaluated here (m̂ = m_p)
  PositionGains gains;
  Eigen::VectorXcd eigenvalues;                ///< of A2, sorted by decreasing real part, 1/s
  double spectral_abscissa = 0.0;              ///< max Re λ(A2), 1/s
  std::vector<StabilityCondition> conditions;  ///< RouthHurwitzConditions
  bool routh_hurwitz_pass = false;
  LyapunovSolution lyapunov;  ///< P2 of eq. (81), Q = I (matrix dropped for reports)
  /// Informational, not part of `pass`: spectral abscissa of the 11×11 loop with the
  /// (sign-corrected) mass estimator as a state (AugmentedClosedLoopMatrix).
  double estimator_spectral_abscissa = 0.0;
  bool pass = false;  ///< routh_hurwitz_pass && spectral_abscissa ≤ −margin
};

/// A stability certificate of a gain schedule over a list of payload masses.
struct StabilityCertificate {
  std::string schedule;  ///< GainSchedule::description()
  CertificateOptions options;
  std::vector<MassCertificate> masses;
  bool pass = false;  ///< every mass passes (and there is at least one)
};

/// Evaluates the schedule at each mass and certifies A2 there. Throws std::invalid_argument on
/// an empty mass list, a negative or non-finite mass, or invalid options.
StabilityCertificate CertifyGainSchedule(const GainSchedule& schedule,
                                         const std::vector<double>& masses,
                                         const CertificateOptions& options);

/// A human-readable report: one summary line per mass, then any failing conditions.
std::string FormatCertificateText(const StabilityCertificate& certificate);

/// The certificate as JSON (non-finite numbers become null).
nlohmann::json CertificateToJson(const StabilityCertificate& certificate);

/// Parses a mass range "a:b:step" (kg) into a, a + step, ..., up to b inclusive (b is
/// included when (b − a)/step is an integer up to 1e-9), or a single mass "a". Throws
/// std::invalid_argument with a message naming the problem (bad number, a < 0, b < a,
/// step ≤ 0, more than 100000 points).
std::vector<double> ParseMassRange(std::string_view spec);

}  // namespace slung
