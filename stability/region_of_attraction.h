#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <functional>
#include <vector>

namespace slung {

/// Whether the nonlinear system started at the deviation x0 (from the equilibrium) converges.
/// Called from several threads at once when jobs > 1, so it must not share mutable state.
using ConvergenceTest = std::function<bool(const Eigen::VectorXd& x0)>;

/// Settings of EstimateRegionOfAttraction.
struct RegionOfAttractionOptions {
  int directions = 64;         ///< states sampled on the boundary xᵀPx = c at every level tried
  int validation = 1000;       ///< states sampled at the final level: half on, half inside it
  double initial_level = 1.0;  ///< first c tried
  double max_level = 1e6;      ///< c is not searched above this (reported as open)
  double min_level = 1e-12;    ///< nor below this (reported as none)
  double relative_tolerance = 0.01;  ///< bisection on c stops when c_fail/c_pass ≤ 1 + this
  uint64_t seed = 1;                 ///< of the sampled directions (deterministic)
  int jobs = 1;                      ///< convergence tests run in parallel (ParallelFor)
  /// Validation rounds that may lower the level: a failing validation state joins the boundary
  /// directions and the level is searched again below, then validated with fresh samples.
  int max_refinements = 5;
};

/// The largest sublevel set Ω_c = {x : xᵀPx ≤ c} from whose sampled boundary every trial
/// converged: an empirical estimate of the region of attraction (sampling can miss a bad
/// direction, so it is an estimate from above of the largest such set, checked by the
/// validation samples).
struct RegionOfAttractionEstimate {
  double level = 0.0;            ///< c: every boundary sample converged (0: none at min_level)
  double failed_level = 0.0;     ///< the smallest c tried where some sample did not (∞: none)
  Eigen::VectorXd failed_state;  ///< a sample that did not converge at failed_level (empty: none)
  int boundary_trials = 0;       ///< convergence tests of the search
  int validation_trials = 0;     ///< of the last validation round (at `level`)
  int validation_failures = 0;   ///< of the last round: 0 unless max_refinements ran out
  int refinements = 0;           ///< earlier rounds whose failures lowered the level
  int refuted_validation_trials = 0;         ///< flights of those rounds
  int refuted_validation_failures = 0;       ///< their failures
  Eigen::VectorXd first_validation_failure;  ///< empty: none
  /// Semi-axis of Ω_c along each coordinate axis: √(c / (P⁻¹)_ii⁻¹) = √(c (P⁻¹)_ii), the
  /// largest |x_i| in Ω_c.
  Eigen::VectorXd axis_extent;
  /// Along each coordinate axis e_i: the largest s with every point of [0, s] e_i tried
  /// converging (bisection from the boundary of Ω_c, same tolerance), so s ≥ the largest
  /// offset of that coordinate alone the system recovers from; only for `axes` requested.
  std::vector<int> axes;
  std::vector<double> axis_recovery;
  /// 1 where no offset tried along that axis failed (up to √(max_level (P⁻¹)_ii)): the
  /// recovery is at least axis_recovery there, not bounded by it.
  std::vector<char> axis_unbounded;
  int axis_trials = 0;
};

/// Samples `directions` unit vectors u (Gaussian, normalised; fixed for the whole search), maps
/// them to the boundary x = √c L⁻ᵀu of Ω_c (P = LLᵀ), and finds by doubling, halving and then
/// geometric bisection the largest c at which `converges` holds for all of them. Then runs
/// `validation` trials at that c — even-numbered ones on the boundary, odd ones uniform
/// inside (radius √c·r^(1/n)) — with fresh directions (and, while some fail, adds them to the
/// directions, searches again below and validates again: RegionOfAttractionOptions::
/// max_refinements), and for each index in `axes` bisects
/// the largest offset along that axis alone. Deterministic for a given seed whatever `jobs`.
/// Throws std::invalid_argument unless P is symmetric positive definite and the options are
/// positive and ordered (min_level ≤ initial_level ≤ max_level).
RegionOfAttractionEstimate EstimateRegionOfAttraction(const Eigen::MatrixXd& p,
                                                      const ConvergenceTest& converges,
                                                      const RegionOfAttractionOptions& options,
                                                      const std::vector<int>& axes = {});

}  // namespace slung
