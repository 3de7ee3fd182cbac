#include "design/gain_schedule_design.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "analysis/metrics.h"
#include "closed_loop/closed_loop.h"
#include "common/parallel_for.h"
#include "common/string_format.h"
#include "config/gain_schedule_yaml.h"
#include "design/design_constraints.h"
#include "stability/closed_loop_matrix.h"
#include "stability/disturbance_closed_loop.h"
#include "stability/lyapunov.h"
#include "systems/simulation/simulation_error.h"
#include "systems/simulation/simulator.h"

namespace slung {
namespace {

double CableLength(const DesignConfig& c) { return c.scenarios.front().vehicle.cable_length; }
double Gravity(const DesignConfig& c) { return c.scenarios.front().vehicle.gravity; }

void SetKnotGain(PositionGains* g, int which, double value) {
  switch (static_cast<KnotGain>(which)) {
    case KnotGain::kKpqXy:
      g->kpq.x() = g->kpq.y() = value;
      break;
    case KnotGain::kKpqZ:
      g->kpq.z() = value;
      break;
    case KnotGain::kKdqXy:
      g->kdq.x() = g->kdq.y() = value;
      break;
    case KnotGain::kKdqZ:
      g->kdq.z() = value;
      break;
    case KnotGain::kKpl:
      g->kpl.setConstant(value);
      break;
    case KnotGain::kKdl:
      g->kdl.setConstant(value);
      break;
  }
}

// The x/y mean for the shared gains (a user schedule need not be symmetric).
double GetKnotGain(const PositionGains& g, int which) {
  switch (static_cast<KnotGain>(which)) {
    case KnotGain::kKpqXy:
      return 0.5 * (g.kpq.x() + g.kpq.y());
    case KnotGain::kKpqZ:
      return g.kpq.z();
    case KnotGain::kKdqXy:
      return 0.5 * (g.kdq.x() + g.kdq.y());
    case KnotGain::kKdqZ:
      return g.kdq.z();
    case KnotGain::kKpl:
      return 0.5 * (g.kpl.x() + g.kpl.y());
    case KnotGain::kKdl:
      return 0.5 * (g.kdl.x() + g.kdl.y());
  }
  return 0.0;
}

// The estimator of `values` (DisturbanceGain order; x and y share their gains).
DisturbanceEstimatorParameters DisturbanceFromValues(
    const std::array<double, kNumDisturbanceGains>& v) {
  DisturbanceEstimatorParameters p;
  p.rate << v[0], v[0], v[1];
  p.leakage << v[2], v[2], v[3];
  return p;
}

template <int N>
double MaxRealEigenvalue(const Eigen::Matrix<double, N, N>& a) {
  const Eigen::EigenSolver<Eigen::Matrix<double, N, N>> solver(a, /*computeEigenvectors=*/false);
  if (solver.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
  return solver.eigenvalues().real().maxCoeff();
}

FlightCaseResult FlyOne(const GainSchedule& schedule, const Scenario& base, double mass,
                        double log_period, bool rotor_thrust) {
  Scenario s = base;
  s.vehicle.payload_mass = mass;
  s.gain_schedule = std::shared_ptr<const GainSchedule>(schedule.Clone());
  s.gain_schedule_file.clear();
  s.log_period = log_period;
  FlightCaseResult r;
  r.scenario = base.name;
  r.payload_mass = mass;
  try {
    // The rotor commands need the torques, which only the full log records.
    ClosedLoop loop = BuildClosedLoop(s, rotor_thrust ? FlightLog::kFull : FlightLog::kMetrics);
    Simulator simulator(*loop.diagram, nullptr, s.integrator);
    simulator.AdvanceTo(s.duration);
    const TimeSeries& log = loop.logger->FindLog(simulator.get_context());
    r.work = static_cast<double>(simulator.statistics().rhs_evaluations + log.size());
    const RunMetrics m = ComputeRunMetrics(log);
    r.iae << m.x.iae, m.y.iae, m.z.iae, m.alpha.iae, m.beta.iae;
    r.max_thrust = log.Column("thrust").maxCoeff();
    if (rotor_thrust) {
      const Eigen::Vector2d rotor = RotorThrustRange(log, DesignRotors(s));
      r.min_rotor_thrust = rotor[0];
      r.max_rotor_thrust = rotor[1];
    }
    if (!r.iae.allFinite() || !std::isfinite(r.max_thrust)) {
      r.failed = true;
      r.failure = "non-finite IAE or thrust";
    }
  } catch (const SimulationError& e) {
    r.failed = true;
    r.failure = e.what();
  }
  return r;
}

// Case indices most expected work first (ties, and no expectation: in case order). Started in
// this order, the last flights to start are the shortest, so no thread waits long for another.
std::vector<int> LongestFirst(std::span<const double> expected_work, int n) {
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  if (static_cast<int>(expected_work.size()) != n) return order;
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return expected_work[a] > expected_work[b]; });
  return order;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
ScheduleParametrization::ScheduleParametrization(const DesignConfig& config) : config_(config) {
  if (config.knots.empty()) throw std::invalid_argument("design: no mass knots");
  if (config.scenarios.empty()) throw std::invalid_argument("design: no scenarios");
  for (int g = 0; g < kNumKnotGains; ++g) {
    if (!config.gains[g].fixed) free_gains_.push_back(g);
  }
  km_free_ = !config.km.fixed;
  if (config.controller == ControllerType::kDisturbanceAdaptive) {
    for (int g = 0; g < kNumDisturbanceGains; ++g) {
      if (!config.disturbance[g].fixed) free_disturbance_.push_back(g);
    }
  }
  const int n = static_cast<int>(free_gains_.size() * config.knots.size()) + (km_free_ ? 1 : 0) +
                static_cast<int>(free_disturbance_.size());
  lower_.resize(n);
  upper_.resize(n);
  int i = 0;
  for (size_t k = 0; k < config.knots.size(); ++k) {
    for (int g : free_gains_) {
      lower_[i] = std::log(config.gains[g].min);
      upper_[i] = std::log(config.gains[g].max);
      ++i;
    }
  }
  if (km_free_) {
    lower_[i] = std::log(config.km.min);
    upper_[i] = std::log(config.km.max);
    ++i;
  }
  for (int g : free_disturbance_) {
    lower_[i] = std::log(config.disturbance[g].min);
    upper_[i] = std::log(config.disturbance[g].max);
    ++i;
  }
}

Eigen::VectorXd ScheduleParametrization::Initial() const {
  Eigen::VectorXd x(size());
  int i = 0;
  for (size_t k = 0; k < config_.knots.size(); ++k) {
    for (int g : free_gains_) x[i++] = std::log(config_.gains[g].initial);
  }
  if (km_free_) x[i++] = std::log(config_.km.initial);
  for (int g : free_disturbance_) x[i++] = std::log(config_.disturbance[g].initial);
  return x;
}

KnotGainSchedule ScheduleParametrization::ToSchedule(const Eigen::VectorXd& x) const {
  if (x.size() != size()) throw std::invalid_argument("design: decision vector has wrong size");
  std::vector<GainKnot> knots(config_.knots.size());
  const double km = km_free_ ? std::exp(x[DisturbanceOffset() - 1]) : config_.km.initial;
  int i = 0;
  for (size_t k = 0; k < knots.size(); ++k) {
    knots[k].mass = config_.knots[k];
    for (int g = 0; g < kNumKnotGains; ++g) {
      if (config_.gains[g].fixed) SetKnotGain(&knots[k].gains, g, config_.gains[g].initial);
    }
    for (int g : free_gains_) SetKnotGain(&knots[k].gains, g, std::exp(x[i++]));
    knots[k].gains.km = km;
  }
  return KnotGainSchedule(std::move(knots), config_.interpolation);
}

Eigen::VectorXd ScheduleParametrization::FromSchedule(const GainSchedule& schedule) const {
  Eigen::VectorXd x(size());
  int i = 0;
  for (double mass : config_.knots) {
    const PositionGains g = schedule.Evaluate(mass);
    for (int gain : free_gains_) {
      x[i] = std::log(std::max(GetKnotGain(g, gain), 1e-300));
      x[i] = std::clamp(x[i], lower_[i], upper_[i]);
      ++i;
    }
  }
  if (km_free_) {
    x[i] = std::clamp(std::log(std::max(schedule.Evaluate(config_.knots.front()).km, 1e-300)),
                      lower_[i], upper_[i]);
    ++i;
  }
  for (int g : free_disturbance_) x[i++] = std::log(config_.disturbance[g].initial);
  return x;
}

DisturbanceEstimatorParameters ScheduleParametrization::ToDisturbance(
    const Eigen::VectorXd& x) const {
  if (x.size() != size()) throw std::invalid_argument("design: decision vector has wrong size");
  std::array<double, kNumDisturbanceGains> v;
  for (int g = 0; g < kNumDisturbanceGains; ++g) v[g] = config_.disturbance[g].initial;
  int i = DisturbanceOffset();
  for (int g : free_disturbance_) v[g] = std::exp(x[i++]);
  return DisturbanceFromValues(v);
}

std::vector<std::string> ScheduleParametrization::Names() const {
  std::vector<std::string> names;
  for (double mass : config_.knots) {
    const std::string at = StrFormat("@%g", mass);
    for (int g : free_gains_) names.push_back(kKnotGainNames[g] + at);
  }
  if (km_free_) names.push_back("km");
  for (int g : free_disturbance_) names.push_back(kDisturbanceGainNames[g]);
  return names;
}

double MaxSpectralAbscissa(const GainSchedule& schedule, const std::vector<double>& masses,
                           double cable_length, double gravity) {
  double worst = -std::numeric_limits<double>::infinity();
  for (double m : masses) {
    const PositionGains g = schedule.Evaluate(m);
    worst = std::max(worst, MaxRealEigenvalue<4>(XBetaBlock(g, cable_length, gravity)));
    worst = std::max(worst, MaxRealEigenvalue<4>(YAlphaBlock(g, cable_length, gravity)));
    worst = std::max(worst, MaxRealEigenvalue<2>(VerticalBlock(g)));
  }
  return worst;
}

double MaxDisturbanceAdaptiveAbscissa(const GainSchedule& schedule,
                                      const std::vector<double>& masses, const Scenario& nominal,
                                      const DisturbanceEstimatorParameters& disturbance) {
  LinearModelParameters model;
  model.quadrotor_mass = nominal.vehicle.quadrotor_mass;
  model.cable_length = nominal.vehicle.cable_length;
  model.gravity = nominal.vehicle.gravity;
  double worst = -std::numeric_limits<double>::infinity();
  for (double m : masses) {
    worst = std::max(
        worst, MaxRealEigenvalue<DisturbanceLoopState::kSize>(DisturbanceAdaptiveClosedLoopMatrix(
                   schedule.Evaluate(m), m, model, disturbance)));
  }
  return worst;
}

DisturbanceEstimatorParameters InitialDisturbanceGains(const DesignConfig& c) {
  std::array<double, kNumDisturbanceGains> v;
  for (int g = 0; g < kNumDisturbanceGains; ++g) v[g] = c.disturbance[g].initial;
  return DisturbanceFromValues(v);
}

double DesignAbscissa(const GainSchedule& schedule, const DesignConfig& config,
                      const DisturbanceEstimatorParameters& disturbance,
                      const std::vector<double>& masses) {
  if (config.controller == ControllerType::kDisturbanceAdaptive) {
    return MaxDisturbanceAdaptiveAbscissa(schedule, masses, config.scenarios.front(), disturbance);
  }
  return MaxSpectralAbscissa(schedule, masses, CableLength(config), Gravity(config));
}

std::vector<Scenario> WithDisturbanceGains(std::vector<Scenario> scenarios,
                                           const DisturbanceEstimatorParameters& disturbance) {
  for (Scenario& s : scenarios) {
    if (s.controller != ControllerType::kDisturbanceAdaptive) continue;
    s.disturbance_estimator.rate = disturbance.rate;
    s.disturbance_estimator.leakage = disturbance.leakage;
  }
  return scenarios;
}

std::vector<FlightCaseResult> FlyCases(const GainSchedule& schedule,
                                       const std::vector<Scenario>& scenarios,
                                       const std::vector<double>& masses, double log_period,
                                       int jobs, bool rotor_thrust,
                                       std::span<const double> expected_work) {
  struct Case {
    const Scenario* scenario;
    double mass;
  };
  std::vector<Case> cases;
  for (const Scenario& s : scenarios) {
    if (masses.empty()) {
      cases.push_back({&s, s.vehicle.payload_mass});
    } else {
      for (double m : masses) cases.push_back({&s, m});
    }
  }
  const int n = static_cast<int>(cases.size());
  const std::vector<int> order = LongestFirst(expected_work, n);
  std::vector<FlightCaseResult> results(n);
  ParallelFor(n, jobs, [&](int k) {
    const int i = order[k];
    results[i] = FlyOne(schedule, *cases[i].scenario, cases[i].mass, log_period, rotor_thrust);
  });
  return results;
}

namespace {

// DesignAbscissa over contiguous parts of `masses` on `jobs` threads: a maximum does not depend
// on how its terms are grouped, so the value is the one-thread value bit for bit.
double DesignAbscissaOnThreads(const GainSchedule& schedule, const DesignConfig& config,
                               const DisturbanceEstimatorParameters& disturbance,
                               const std::vector<double>& masses, int jobs) {
  const int parts = std::max(1, std::min(jobs, static_cast<int>(masses.size())));
  std::vector<double> worst(parts);
  ParallelFor(parts, parts, [&](int p) {
    const size_t begin = masses.size() * p / parts, end = masses.size() * (p + 1) / parts;
    worst[p] = DesignAbscissa(schedule, config, disturbance,
                              std::vector<double>(masses.begin() + begin, masses.begin() + end));
  });
  return *std::max_element(worst.begin(), worst.end());
}

ScheduleEvaluation EvaluateFlights(const GainSchedule& schedule, const DesignConfig& config,
                                   int jobs, const DisturbanceEstimatorParameters& disturbance,
                                   std::span<const double> expected_work) {
  ScheduleEvaluation e;
  e.max_abscissa =
      DesignAbscissaOnThreads(schedule, config, disturbance, config.StabilityMasses(), jobs);
  e.stability_ok = e.max_abscissa <= -config.margin;
  if (!(e.max_abscissa < 0.0)) return e;  // unstable linear loop: not flown, infeasible
  e.cases =
      config.controller == ControllerType::kDisturbanceAdaptive
          ? FlyCases(schedule, WithDisturbanceGains(config.scenarios, disturbance), config.masses,
                     config.log_period, jobs, config.rotor_limits, expected_work)
          : FlyCases(schedule, config.scenarios, config.masses, config.log_period, jobs,
                     config.rotor_limits, expected_work);
  // Summed in the fixed (scenario, mass) order, so the value is independent of `jobs`.
  double objective = 0.0;
  double max_thrust = 0.0;
  for (const FlightCaseResult& c : e.cases) {
    if (c.failed) {
      e.simulation_failed = true;
      continue;
    }
    objective += config.weights.dot(c.iae);
    max_thrust = std::max(max_thrust, c.max_thrust);
  }
  if (e.simulation_failed) return e;
  e.objective = objective;
  e.max_thrust = max_thrust;
  e.thrust_ok = max_thrust <= config.max_thrust;
  return e;
}

}  // namespace

ScheduleEvaluation EvaluateSchedule(const GainSchedule& schedule, const DesignConfig& config,
                                    int jobs, const DesignConstraints* constraints,
                                    const DisturbanceEstimatorParameters* disturbance,
                                    std::span<const double> expected_work) {
  ScheduleEvaluation e = EvaluateFlights(
      schedule, config, jobs,
      disturbance != nullptr ? *disturbance : InitialDisturbanceGains(config), expected_work);
  if (constraints != nullptr) {
    e.constraints = constraints->Evaluate(schedule, e);
  } else if (DesignConstraints::AnyEnabled(config)) {
    e.constraints = DesignConstraints(config, jobs).Evaluate(schedule, e);
  }
  return e;
}

double SmoothStageCost(const GainSchedule& schedule, const std::vector<double>& masses,
                       double margin, double cable_length, double gravity) {
  if (masses.empty()) throw std::invalid_argument("SmoothStageCost: no masses");
  double total = 0.0;
  for (double m : masses) {
    Matrix10d a = ClosedLoopMatrix(schedule.Evaluate(m), cable_length, gravity);
    a.diagonal().array() += margin;
    if (MaxRealEigenvalue<10>(a) >= 0.0) return std::numeric_limits<double>::infinity();
    const LyapunovSolution p = SolveContinuousLyapunov(a);
    if (!p.unique || !(p.min_eigenvalue > 0.0)) return std::numeric_limits<double>::infinity();
    total += p.p.trace();
  }
  return total / static_cast<double>(masses.size());
}

}  // namespace slung
