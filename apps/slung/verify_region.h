// `slung verify --region-of-attraction M`: the empirical region of attraction of the nonlinear
// hover loop (stability/region_of_attraction.h, campaigns/recovery_flight.h).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "stability/region_of_attraction.h"
#include "systems/controllers/gain_schedule.h"

namespace slung::cli {

/// What --region-of-attraction computed at one payload mass.
struct RegionResult {
  double payload_mass = 0.0;  ///< kg (true mass and initial estimate)
  Eigen::MatrixXd p;          ///< Lyapunov matrix of A2 at that mass (AᵀP + PA = −I)
  RegionOfAttractionEstimate estimate;
};

/// Flies the var-param controller with `schedule` (default scenario otherwise: set point
/// [1, 1, 1] m, drag, 30 rad/s attitude loop, the estimator started at the true mass) from
/// sampled deviations of A2's state, `jobs` flights at a time. Throws BadInput when A2 is not
/// Hurwitz at that mass (no quadratic Lyapunov function of the linear loop).
RegionResult RegionOfAttraction(const GainSchedule& schedule, double payload_mass, int directions,
                                int validation, int jobs);

std::string FormatRegionText(const RegionResult& r);
nlohmann::json RegionToJson(const RegionResult& r);

}  // namespace slung::cli
