#include "apps/slung/verify_region.h"

#include <cmath>
#include <sstream>

#include "apps/slung/cli_common.h"
#include "campaigns/recovery_flight.h"
#include "common/string_format.h"
#include "config/scenario.h"
#include "stability/closed_loop_matrix.h"
#include "stability/lyapunov.h"

namespace slung::cli {
namespace {

constexpr const char* kStateNames[10] = {"e_x",  "e_y",   "e_z",  "de_x",   "de_y",
                                         "de_z", "alpha", "beta", "dalpha", "dbeta"};
// The axes whose largest recovered offset is bisected: e_x, e_z, alpha, beta.
const std::vector<int> kAxes = {0, 2, 6, 7};

nlohmann::json Vector(const Eigen::VectorXd& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v(i));
  return a;
}

}  // namespace

RegionResult RegionOfAttraction(const GainSchedule& schedule, double payload_mass, int directions,
                                int validation, int jobs) {
  Scenario base;
  base.vehicle.payload_mass = payload_mass;
  base.gain_schedule = std::shared_ptr<const GainSchedule>(schedule.Clone());
  base.initial_mass_estimate = payload_mass;
  base.log_period = 0.05;
  RegionResult r;
  r.payload_mass = payload_mass;
  const LyapunovSolution lyapunov = SolveContinuousLyapunov(ClosedLoopMatrix(
      schedule.Evaluate(payload_mass), base.vehicle.cable_length, base.vehicle.gravity));
  if (!lyapunov.unique || !(lyapunov.min_eigenvalue > 0.0)) {
    throw BadInput{
        "--region-of-attraction: A2 is not Hurwitz at m_p = " + StrFormat("%g", payload_mass) +
        " kg: no Lyapunov function to take a "
        "sublevel set of"};
  }
  r.p = 0.5 * (lyapunov.p + lyapunov.p.transpose());
  const RecoveryCriteria criteria;
  RegionOfAttractionOptions options;
  options.directions = directions;
  options.validation = validation;
  options.jobs = jobs;
  options.relative_tolerance = 0.02;
  r.estimate = EstimateRegionOfAttraction(
      r.p, [&](const Eigen::VectorXd& z) { return RecoversFrom(base, z, criteria); }, options,
      kAxes);
  return r;
}

std::string FormatRegionText(const RegionResult& r) {
  const RegionOfAttractionEstimate& e = r.estimate;
  std::ostringstream out;
  out << "\nRegion of attraction at m_p = " << StrFormat("%g", r.payload_mass)
      << " kg (EMPIRICAL: flights of the nonlinear loop, not a proof)\n"
      << "  V = z^T P z, A2^T P + P A2 = -I; every flight from " << e.boundary_trials
      << " sampled states on the boundaries tried recovered up to V = c\n"
      << "  c = " << StrFormat("%.4g", e.level) << " (a boundary flight failed at "
      << (std::isfinite(e.failed_level) ? StrFormat("%.4g", e.failed_level) : "none") << ")\n"
      << "  validation at c: " << e.validation_failures << " of " << e.validation_trials
      << " flights (half on, half inside the boundary) did not recover";
  if (e.refinements > 0) {
    out << "\n  (c was lowered " << e.refinements
        << " times by earlier validation rounds: " << e.refuted_validation_failures << " of "
        << e.refuted_validation_trials
        << " flights failed; their states joined the boundary directions)";
  }
  out << "\n"
      << "  extent of V <= c along each state:";
  for (int i = 0; i < 10; ++i) {
    out << (i % 5 == 0 ? "\n    " : "  ") << kStateNames[i] << " "
        << StrFormat("%.3g", e.axis_extent(i));
  }
  out << "\n  largest offset recovered alone (bisection on flights, 2 %):";
  for (size_t k = 0; k < e.axes.size(); ++k) {
    out << "  " << kStateNames[e.axes[k]] << " " << (e.axis_unbounded[k] ? ">= " : "")
        << StrFormat("%.3g", e.axis_recovery[k]);
  }
  out << "\n";
  return out.str();
}

nlohmann::json RegionToJson(const RegionResult& r) {
  const RegionOfAttractionEstimate& e = r.estimate;
  nlohmann::json j;
  j["payload_mass"] = r.payload_mass;
  j["empirical"] = true;
  j["state"] = std::vector<std::string>(std::begin(kStateNames), std::end(kStateNames));
  j["level"] = e.level;
  j["failed_level"] = std::isfinite(e.failed_level) ? nlohmann::json(e.failed_level) : nullptr;
  j["failed_state"] = Vector(e.failed_state);
  j["boundary_flights"] = e.boundary_trials;
  j["validation"] = {{"flights", e.validation_trials},
                     {"failures", e.validation_failures},
                     {"first_failure", Vector(e.first_validation_failure)},
                     {"refinements", e.refinements},
                     {"refuted_flights", e.refuted_validation_trials},
                     {"refuted_failures", e.refuted_validation_failures}};
  j["axis_extent"] = Vector(e.axis_extent);
  nlohmann::json axes = nlohmann::json::object();
  for (size_t k = 0; k < e.axes.size(); ++k) {
    axes[kStateNames[e.axes[k]]] = {{"offset", e.axis_recovery[k]},
                                    {"unbounded", e.axis_unbounded[k] != 0}};
  }
  j["largest_recovered_offset"] = axes;
  j["axis_flights"] = e.axis_trials;
  nlohmann::json p = nlohmann::json::array();
  for (Eigen::Index i = 0; i < r.p.rows(); ++i) p.push_back(Vector(r.p.row(i).transpose()));
  j["p"] = p;
  return j;
}

}  // namespace slung::cli
