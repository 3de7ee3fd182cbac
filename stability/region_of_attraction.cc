#include "stability/region_of_attraction.h"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "common/parallel_for.h"

namespace slung {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Unit vectors from normalised Gaussian samples (the uniform distribution on the sphere).
std::vector<Eigen::VectorXd> Directions(int count, int n, std::mt19937_64* rng) {
  std::normal_distribution<double> normal;
  std::vector<Eigen::VectorXd> u(count, Eigen::VectorXd(n));
  for (Eigen::VectorXd& v : u) {
    do {
      for (int i = 0; i < n; ++i) v(i) = normal(*rng);
    } while (v.norm() < 1e-12);
    v.normalize();
  }
  return u;
}

// Runs `converges` on every state; returns the index of the first that fails, or −1.
int FirstFailure(const std::vector<Eigen::VectorXd>& states, const ConvergenceTest& converges,
                 int jobs, int* trials) {
  std::vector<char> ok(states.size(), 0);
  ParallelFor(static_cast<int>(states.size()), jobs,
              [&](int i) { ok[i] = converges(states[i]) ? 1 : 0; });
  *trials += static_cast<int>(states.size());
  for (size_t i = 0; i < ok.size(); ++i) {
    if (!ok[i]) return static_cast<int>(i);
  }
  return -1;
}

// The largest s ≤ s_max, to a relative tolerance, with `converges(s·direction)` for every s
// tried (doubling from s0, then bisection).
double LargestOffset(const Eigen::VectorXd& direction, const ConvergenceTest& converges, double s0,
                     double s_max, double tolerance, int* trials, char* unbounded) {
  double pass = 0.0, fail = kInf, s = s0;
  while (fail == kInf && s <= s_max) {
    ++*trials;
    if (converges(s * direction)) {
      pass = s;
      s *= 2.0;
    } else {
      fail = s;
    }
  }
  *unbounded = fail == kInf ? 1 : 0;
  if (fail == kInf) return pass;
  if (pass == 0.0) {
    for (s = fail / 2.0; s > 1e-9 * s0; s /= 2.0) {
      ++*trials;
      if (converges(s * direction)) {
        pass = s;
        break;
      }
      fail = s;
    }
    if (pass == 0.0) return 0.0;
  }
  while (fail / pass > 1.0 + tolerance) {
    s = std::sqrt(pass * fail);
    ++*trials;
    (converges(s * direction) ? pass : fail) = s;
  }
  return pass;
}

// The largest level c (to the relative tolerance) at which all_converge(c) holds: doubling or
// halving from `start` (`fail` when a failing level is already known), then geometric bisection.
template <typename Test>
double Bisect(const Test& all_converge, double start, double fail,
              const RegionOfAttractionOptions& o) {
  double pass = 0.0, c = start;
  if (fail == kInf && all_converge(c)) {
    for (pass = c; fail == kInf && pass < o.max_level;) {
      c = std::min(2.0 * pass, o.max_level);
      (all_converge(c) ? pass : fail) = c;
    }
  } else {
    for (fail = c; pass == 0.0 && fail > o.min_level;) {
      c = std::max(fail / 2.0, o.min_level);
      (all_converge(c) ? pass : fail) = c;
    }
  }
  while (pass > 0.0 && fail < kInf && fail / pass > 1.0 + o.relative_tolerance) {
    c = std::sqrt(pass * fail);
    (all_converge(c) ? pass : fail) = c;
  }
  return pass;
}

void CheckOptions(const Eigen::MatrixXd& p, const RegionOfAttractionOptions& o) {
  if (p.rows() == 0 || p.rows() != p.cols() || !p.allFinite() ||
      (p - p.transpose()).norm() > 1e-12 * p.norm()) {
    throw std::invalid_argument("EstimateRegionOfAttraction: P must be square and symmetric");
  }
  if (o.directions < 1 || o.validation < 0 || !(o.min_level > 0.0) ||
      !(o.initial_level >= o.min_level) || !(o.max_level >= o.initial_level) ||
      !std::isfinite(o.max_level) || !(o.relative_tolerance > 0.0)) {
    throw std::invalid_argument(
        "EstimateRegionOfAttraction: expected directions >= 1, validation >= 0, 0 < min_level "
        "<= initial_level <= max_level < inf, relative_tolerance > 0");
  }
}

}  // namespace

RegionOfAttractionEstimate EstimateRegionOfAttraction(const Eigen::MatrixXd& p,
                                                      const ConvergenceTest& converges,
                                                      const RegionOfAttractionOptions& o,
                                                      const std::vector<int>& axes) {
  CheckOptions(p, o);
  const int n = static_cast<int>(p.rows());
  const Eigen::LLT<Eigen::MatrixXd> llt(p);
  if (llt.info() != Eigen::Success) {
    throw std::invalid_argument("EstimateRegionOfAttraction: P is not positive definite");
  }
  // x = L⁻ᵀ u has xᵀPx = uᵀL⁻¹ L Lᵀ L⁻ᵀ u = |u|².
  const Eigen::MatrixXd to_boundary = llt.matrixU().solve(Eigen::MatrixXd::Identity(n, n));  // Lᵀ⁻¹
  std::mt19937_64 rng(o.seed);
  std::vector<Eigen::VectorXd> unit = Directions(o.directions, n, &rng);
  for (Eigen::VectorXd& u : unit) u = to_boundary * u;
  RegionOfAttractionEstimate r;
  r.failed_level = kInf;
  auto all_converge = [&](double c) {
    std::vector<Eigen::VectorXd> states(unit.size());
    for (size_t i = 0; i < unit.size(); ++i) states[i] = std::sqrt(c) * unit[i];
    const int bad = FirstFailure(states, converges, o.jobs, &r.boundary_trials);
    if (bad >= 0 && c < r.failed_level) r.failed_level = c, r.failed_state = states[bad];
    return bad < 0;
  };
  double pass = Bisect(all_converge, o.initial_level, kInf, o);
  // Validation with fresh samples; a failing one joins the boundary directions and the level is
  // searched again below, so that the level reported has a validation round without failures.
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (int round = 0; pass > 0.0 && o.validation > 0; ++round) {
    std::vector<Eigen::VectorXd> states = Directions(o.validation, n, &rng);
    for (size_t i = 0; i < states.size(); ++i) {
      const double radius = i % 2 == 0 ? 1.0 : std::pow(uniform(rng), 1.0 / n);
      states[i] = std::sqrt(pass) * radius * (to_boundary * states[i]);
    }
    std::vector<char> ok(states.size(), 0);
    ParallelFor(static_cast<int>(states.size()), o.jobs,
                [&](int i) { ok[i] = converges(states[i]) ? 1 : 0; });
    r.validation_trials = static_cast<int>(states.size());
    r.validation_failures = 0;
    r.first_validation_failure.resize(0);
    for (size_t i = 0; i < ok.size(); ++i) {
      if (ok[i]) continue;
      if (r.validation_failures++ == 0) r.first_validation_failure = states[i];
      unit.push_back(states[i] / std::sqrt(states[i].dot(p * states[i])));
    }
    if (r.validation_failures == 0 || round == o.max_refinements) break;
    ++r.refinements;
    r.refuted_validation_trials += r.validation_trials;
    r.refuted_validation_failures += r.validation_failures;
    pass = Bisect(all_converge, pass, pass, o);
  }
  r.level = pass;
  const Eigen::MatrixXd p_inverse = llt.solve(Eigen::MatrixXd::Identity(n, n));
  r.axis_extent = (pass * p_inverse.diagonal()).cwiseSqrt();
  r.axes = axes;
  r.axis_recovery.assign(axes.size(), 0.0);
  std::vector<int> trials(axes.size(), 0);
  r.axis_unbounded.assign(axes.size(), 0);
  for (int i : axes) {
    if (i < 0 || i >= n) throw std::invalid_argument("EstimateRegionOfAttraction: bad axis");
  }
  ParallelFor(static_cast<int>(axes.size()), o.jobs, [&](int k) {
    const int i = axes[k];
    const double s0 = pass > 0.0 ? r.axis_extent(i) : std::sqrt(o.min_level * p_inverse(i, i));
    const double s_max = std::sqrt(o.max_level * p_inverse(i, i));
    r.axis_recovery[k] = LargestOffset(Eigen::VectorXd::Unit(n, i), converges, s0, s_max,
                                       o.relative_tolerance, &trials[k], &r.axis_unbounded[k]);
  });
  for (int t : trials) r.axis_trials += t;
  return r;
}

}  // namespace slung
