#include "design/design_constraints.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "stability/continuum_certificate.h"
#include "stability/parameter_lyapunov.h"

namespace slung {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// The value of a guarantee or flight-based constraint that could not be checked (unstable
// grid, failed flight): finite so COBYLA's linear models stay defined, and > 0 (infeasible).
constexpr double kFailed = 1.0;

// lo … hi in n points (lo alone when they coincide).
std::vector<double> Linspace(double lo, double hi, int n) {
  if (!(hi > lo)) return {lo};
  std::vector<double> v(n);
  for (int i = 0; i < n; ++i) v[i] = lo + (hi - lo) * i / (n - 1);
  return v;
}

std::vector<double> Logspace(double lo, double hi, int n) {
  std::vector<double> v = Linspace(std::log(lo), std::log(hi), n);
  for (double& x : v) x = std::exp(x);
  return v;
}

double Abscissa(const Eigen::MatrixXd& a) {
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(a, /*computeEigenvectors=*/false);
  if (solver.info() != Eigen::Success) return kInf;
  return solver.eigenvalues().real().maxCoeff();
}

}  // namespace

RotorConfiguration DesignRotors(const Scenario& scenario) {
  return scenario.rotors.enabled ? scenario.rotors.configuration : RotorConfiguration{};
}

Eigen::Vector2d RotorThrustRange(const TimeSeries& log, const RotorConfiguration& rotors) {
  const RotorMixer mixer(rotors);
  const Eigen::Matrix4d unmix = mixer.mixing_matrix().inverse();
  const int f = log.ColumnIndex("thrust");
  const int tx = log.ColumnIndex("tau_x");
  const int ty = log.ColumnIndex("tau_y");
  const int tz = log.ColumnIndex("tau_z");
  Eigen::Vector2d range(kInf, -kInf);
  for (int k = 0; k < log.size(); ++k) {
    const Eigen::Vector4d wrench(log.value(k, f), log.value(k, tx), log.value(k, ty),
                                 log.value(k, tz));
    const Eigen::Vector4d t = unmix * wrench;
    range[0] = std::min(range[0], t.minCoeff());
    range[1] = std::max(range[1], t.maxCoeff());
  }
  return range;
}

FullLoopParameters NominalFullLoop(const Scenario& s) {
  FullLoopParameters p;
  p.quadrotor_mass = p.assumed_quadrotor_mass = s.vehicle.quadrotor_mass;
  p.cable_length = p.assumed_cable_length = s.vehicle.cable_length;
  p.gravity = s.vehicle.gravity;
  p.inertia_diagonal = s.vehicle.inertia_diagonal;
  p.attitude_frequency = s.attitude_natural_frequency;
  p.attitude_damping = s.attitude_damping_ratio;
  return p;
}

double MaxFullLoopAbscissa(const GainSchedule& schedule, const std::vector<double>& masses,
                           const std::vector<double>& cable_lengths,
                           const std::vector<double>& attitude_frequencies,
                           const FullLoopParameters& nominal) {
  double worst = -kInf;
  FullLoopParameters p = nominal;
  for (double m : masses) {
    const PositionGains gains = schedule.Evaluate(m);
    p.payload_mass = m;
    for (double length : cable_lengths) {
      p.cable_length = length;
      for (double w : attitude_frequencies) {
        p.attitude_frequency = w;
        worst = std::max(worst, Abscissa(FullHoverLoopMatrix(gains, p)));
      }
    }
  }
  return worst;
}

// ---------------------------------------------------------------------------------------------
DesignConstraints::DesignConstraints(const DesignConfig& config, int jobs) : config_(config) {
  if (config.rotor_limits) names_.push_back("rotor_limits");
  if (config.reference_enabled) {
    names_.push_back("reference");
    reference_cases_ = FlyCases(*config.reference_schedule, config.scenarios, config.masses,
                                config.log_period, jobs, config.rotor_limits);
    for (const FlightCaseResult& c : reference_cases_) {
      if (c.failed) {
        throw std::invalid_argument("design: the reference schedule's flight " + c.scenario +
                                    " failed: " + c.failure);
      }
    }
  }
  if (config.continuum) names_.push_back("continuum");
  if (config.uncertainty_enabled) {
    names_.push_back("model_uncertainty");
    DesignConfig grid = config;
    grid.stability_mass_step = config.uncertainty_mass_step;
    uncertainty_masses_ = grid.StabilityMasses();
    cable_lengths_ = Linspace(config.uncertainty_cable_min, config.uncertainty_cable_max, 5);
    attitude_frequencies_ = Logspace(config.uncertainty_attitude_frequency, 3000.0, 8);
  }
  if (config.moving_enabled) names_.push_back("moving_estimate");
}

bool DesignConstraints::AnyEnabled(const DesignConfig& c) {
  return c.rotor_limits || c.reference_enabled || c.continuum || c.uncertainty_enabled ||
         c.moving_enabled;
}

std::vector<ConstraintValue> DesignConstraints::Evaluate(const GainSchedule& schedule,
                                                         const ScheduleEvaluation& e) const {
  // The guarantees are meaningless (and the SDP slow) for a loop unstable on the grid.
  const bool stable = e.max_abscissa < 0.0;
  std::vector<ConstraintValue> values;
  for (const std::string& name : names_) {
    double v = kFailed;
    if (name == "rotor_limits") {
      v = RotorValue(e);
    } else if (name == "reference") {
      v = ReferenceValue(e);
    } else if (!stable) {
      v = kFailed;
    } else if (name == "continuum") {
      v = ContinuumValue(schedule);
    } else if (name == "model_uncertainty") {
      v = UncertaintyValue(schedule);
    } else if (name == "moving_estimate") {
      v = MovingEstimateValue(schedule);
    }
    values.push_back({name, v});
  }
  return values;
}

double DesignConstraints::RotorValue(const ScheduleEvaluation& e) const {
  const double fail = DesignRotors(config_.scenarios.front()).max_thrust;
  if (e.cases.empty() || e.simulation_failed) return fail;
  double worst = -kInf;
  size_t i = 0;
  for (const Scenario& s : config_.scenarios) {
    const RotorConfiguration rotors = DesignRotors(s);
    for (size_t k = 0; k < std::max<size_t>(1, config_.masses.size()); ++k, ++i) {
      const FlightCaseResult& c = e.cases.at(i);
      worst = std::max(
          {worst, c.max_rotor_thrust - rotors.max_thrust, rotors.min_thrust - c.min_rotor_thrust});
    }
  }
  return worst;
}

double DesignConstraints::ReferenceValue(const ScheduleEvaluation& e) const {
  if (e.cases.size() != reference_cases_.size() || e.simulation_failed) return kFailed;
  // A floor on the reference IAE keeps the ratio finite for a channel the reference tracks
  // exactly (1 µm·s or µrad·s is far below anything a flight resolves).
  constexpr double kFloor = 1e-6;
  const double limit = 1.0 + config_.reference_tolerance;
  double worst = -kInf;
  if (config_.reference_each_case) {
    for (size_t i = 0; i < e.cases.size(); ++i) {
      for (int c = 0; c < 5; ++c) {
        const double ref = std::max(reference_cases_[i].iae[c], kFloor);
        worst = std::max(worst, e.cases[i].iae[c] / ref - limit);
      }
    }
    return worst;
  }
  Eigen::Matrix<double, 5, 1> sum = Eigen::Matrix<double, 5, 1>::Zero(), ref = sum;
  for (size_t i = 0; i < e.cases.size(); ++i) {
    sum += e.cases[i].iae;
    ref += reference_cases_[i].iae;
  }
  for (int c = 0; c < 5; ++c) worst = std::max(worst, sum[c] / std::max(ref[c], kFloor) - limit);
  return worst;
}

double DesignConstraints::ContinuumValue(const GainSchedule& schedule) const {
  const Scenario& s = config_.scenarios.front();
  ContinuumOptions o;
  o.mass_min = config_.stability_mass_min;
  o.mass_max = config_.stability_mass_max;
  o.cable_length = s.vehicle.cable_length;
  o.gravity = s.vehicle.gravity;
  o.margin = config_.margin;
  o.band_resolution = 1e-4;  // kg: a design needs the verdict, not the band's exact edges
  return CertifyContinuum(schedule, o).pass ? -1.0 : 1.0;
}

double DesignConstraints::UncertaintyValue(const GainSchedule& schedule) const {
  return MaxFullLoopAbscissa(schedule, uncertainty_masses_, cable_lengths_, attitude_frequencies_,
                             NominalFullLoop(config_.scenarios.front())) +
         config_.margin;
}

double DesignConstraints::MovingEstimateValue(const GainSchedule& schedule) const {
  const Scenario& s = config_.scenarios.front();
  const auto blocks =
      A2BlockPieces(schedule, config_.stability_mass_min, config_.stability_mass_max,
                    s.vehicle.cable_length, s.vehicle.gravity);
  double worst = kInf;  // smallest certified margin over the blocks
  for (const std::vector<MatrixPiece>& block : blocks) {
    ParameterLyapunovResult r = FindParameterLyapunov(block, {config_.margin, false, 0.0});
    if (!r.verified && std::isfinite(config_.moving_rate)) {
      r = FindParameterLyapunov(block, {config_.margin, true, config_.moving_rate});
    }
    if (!r.solved || !std::isfinite(r.certified_margin)) return kFailed;
    // Verified means a proven margin > 0; an unverified candidate is infeasible however close.
    worst = std::min(worst, r.verified ? r.certified_margin : std::min(r.certified_margin, -1e-9));
  }
  return -worst;
}

}  // namespace slung
