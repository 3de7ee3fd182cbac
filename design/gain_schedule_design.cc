#include "design/gain_schedule_design.h"

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <cmath>
#include <nlopt.hpp>
#include <stdexcept>

#include "analysis/metrics.h"
#include "closed_loop/closed_loop.h"
#include "common/parallel_for.h"
#include "common/string_format.h"
#include "config/gain_schedule_yaml.h"
#include "stability/closed_loop_matrix.h"
#include "stability/lyapunov.h"
#include "systems/simulation/simulation_error.h"
#include "systems/simulation/simulator.h"

namespace slung {
namespace {

// The objective value COBYLA sees for a point that could not be flown (unstable linear loop
// or a failed simulation); finite so COBYLA's linear models stay defined, far above any IAE
// of a flyable schedule, and always reported infeasible through the constraints.
constexpr double kPenaltyObjective = 1e4;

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

template <int N>
double MaxRealEigenvalue(const Eigen::Matrix<double, N, N>& a) {
  const Eigen::EigenSolver<Eigen::Matrix<double, N, N>> solver(a, /*computeEigenvectors=*/false);
  if (solver.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
  return solver.eigenvalues().real().maxCoeff();
}

FlightCaseResult FlyOne(const GainSchedule& schedule, const Scenario& base, double mass,
                        double log_period) {
  Scenario s = base;
  s.vehicle.payload_mass = mass;
  s.gain_schedule = std::shared_ptr<const GainSchedule>(schedule.Clone());
  s.gain_schedule_file.clear();
  s.log_period = log_period;
  FlightCaseResult r;
  r.scenario = base.name;
  r.payload_mass = mass;
  try {
    ClosedLoop loop = BuildClosedLoop(s, /*log=*/true);
    Simulator simulator(*loop.diagram, nullptr, s.integrator);
    simulator.AdvanceTo(s.duration);
    const TimeSeries& log = loop.logger->FindLog(simulator.get_context());
    const RunMetrics m = ComputeRunMetrics(log);
    r.iae << m.x.iae, m.y.iae, m.z.iae, m.alpha.iae, m.beta.iae;
    r.max_thrust = log.Column("thrust").maxCoeff();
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

// ---------------------------------------------------------------------------------------------
// Evaluation bookkeeping shared by the NLopt stages: caches the last point (NLopt asks for the
// objective and then each constraint at the same x) and keeps the best feasible point.
class Evaluator {
 public:
  Evaluator(const DesignConfig& config, const ScheduleParametrization& param, int jobs,
            const DesignOptions& options)
      : config_(config), param_(param), jobs_(jobs), options_(options) {}

  const ScheduleEvaluation& Evaluate(const Eigen::VectorXd& x) {
    if (have_last_ && x == last_x_) return last_;
    last_ = EvaluateSchedule(param_.ToSchedule(x), config_, jobs_);
    last_x_ = x;
    have_last_ = true;
    ++evaluations_;
    if (last_.feasible() && last_.objective < best_.objective) {
      best_ = last_;
      best_x_ = x;
      have_best_ = true;
    }
    if (options_.progress) {
      DesignProgress p;
      p.stage = stage_;
      p.evaluations = evaluations_;
      p.objective = last_.objective;
      p.feasible = last_.feasible();
      p.max_abscissa = last_.max_abscissa;
      p.max_thrust = last_.max_thrust;
      p.best_objective = best_.objective;
      p.have_feasible = have_best_;
      options_.progress(p);
    }
    return last_;
  }

  double Objective(const Eigen::VectorXd& x) {
    const ScheduleEvaluation& e = Evaluate(x);
    return std::isfinite(e.objective) ? e.objective : kPenaltyObjective;
  }
  double StabilityConstraint(const Eigen::VectorXd& x) {
    const ScheduleEvaluation& e = Evaluate(x);
    return std::isfinite(e.max_abscissa) ? e.max_abscissa + config_.margin : 1e3;
  }
  double ThrustConstraint(const Eigen::VectorXd& x) {
    const ScheduleEvaluation& e = Evaluate(x);
    // In newtons: relative units made COBYLA's penalty too weak to pull it back from a few
    // newtons over the limit.
    if (e.simulation_failed || !std::isfinite(e.max_thrust)) return config_.max_thrust;
    return e.max_thrust - config_.max_thrust;
  }

  void set_stage(const std::string& stage) { stage_ = stage; }
  int evaluations() const { return evaluations_; }
  bool have_best() const { return have_best_; }
  const ScheduleEvaluation& best() const { return best_; }
  const Eigen::VectorXd& best_x() const { return best_x_; }

 private:
  const DesignConfig& config_;
  const ScheduleParametrization& param_;
  int jobs_;
  const DesignOptions& options_;
  std::string stage_ = "start";
  int evaluations_ = 0;
  bool have_last_ = false;
  Eigen::VectorXd last_x_;
  ScheduleEvaluation last_;
  bool have_best_ = false;
  Eigen::VectorXd best_x_;
  ScheduleEvaluation best_;
};

double NloptObjective(unsigned n, const double* x, double* grad, void* data) {
  if (grad != nullptr) throw std::logic_error("design: derivative-free stages only");
  return static_cast<Evaluator*>(data)->Objective(Eigen::Map<const Eigen::VectorXd>(x, n));
}
double NloptStability(unsigned n, const double* x, double*, void* data) {
  return static_cast<Evaluator*>(data)->StabilityConstraint(
      Eigen::Map<const Eigen::VectorXd>(x, n));
}
double NloptThrust(unsigned n, const double* x, double*, void* data) {
  return static_cast<Evaluator*>(data)->ThrustConstraint(Eigen::Map<const Eigen::VectorXd>(x, n));
}

std::string NloptResultName(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS:
      return "success";
    case nlopt::STOPVAL_REACHED:
      return "stopval reached";
    case nlopt::FTOL_REACHED:
      return "ftol reached";
    case nlopt::XTOL_REACHED:
      return "xtol reached";
    case nlopt::MAXEVAL_REACHED:
      return "maximum evaluations reached";
    case nlopt::MAXTIME_REACHED:
      return "maximum time reached";
    default:
      return "nlopt code " + std::to_string(static_cast<int>(r));
  }
}

// Runs one NLopt stage from x (updated to NLopt's final point; the caller uses the evaluator's
// best feasible point, not this one).
std::string RunNloptStage(nlopt::algorithm algorithm, int max_evaluations, double initial_step,
                          double xtol_rel, const ScheduleParametrization& param,
                          Evaluator* evaluator, Eigen::VectorXd* x) {
  const unsigned n = static_cast<unsigned>(param.size());
  nlopt::opt opt(algorithm, n);
  opt.set_lower_bounds(std::vector<double>(param.lower().data(), param.lower().data() + n));
  opt.set_upper_bounds(std::vector<double>(param.upper().data(), param.upper().data() + n));
  opt.set_min_objective(NloptObjective, evaluator);
  opt.add_inequality_constraint(NloptStability, evaluator, 0.0);
  opt.add_inequality_constraint(NloptThrust, evaluator, 0.0);
  opt.set_maxeval(max_evaluations);
  if (xtol_rel > 0.0) opt.set_xtol_rel(xtol_rel);
  if (initial_step > 0.0) opt.set_initial_step(initial_step);
  std::vector<double> xv(x->data(), x->data() + n);
  for (unsigned i = 0; i < n; ++i) {
    xv[i] = std::clamp(xv[i], param.lower()[i], param.upper()[i]);
  }
  double f = 0.0;
  nlopt::result result;
  try {
    result = opt.optimize(xv, f);
  } catch (const nlopt::roundoff_limited&) {
    result = nlopt::FAILURE;  // the evaluator still holds the best feasible point
  }
  *x = Eigen::Map<Eigen::VectorXd>(xv.data(), n);
  return NloptResultName(result);
}

// ---------------------------------------------------------------------------------------------
// The Ipopt smooth stage: minimise SmoothStageCost over the log gains within bounds, with
// central-difference gradients and a limited-memory Hessian (Ipopt 3.11 has no gradient
// approximation of its own).
class SmoothStageProblem final : public Ipopt::TNLP {
 public:
  SmoothStageProblem(const DesignConfig& config, const ScheduleParametrization& param,
                     Eigen::VectorXd start)
      : config_(config), param_(param), x_(std::move(start)) {
    const double span = config.stability_mass_max - config.stability_mass_min;
    const int n = std::max(1, static_cast<int>(std::ceil(span / config.smooth_mass_step - 1e-9)));
    for (int i = 0; i <= n; ++i) masses_.push_back(config.stability_mass_min + span * i / n);
  }

  double Cost(const Eigen::VectorXd& x) const {
    return SmoothStageCost(param_.ToSchedule(x), masses_, config_.margin, CableLength(config_),
                           Gravity(config_));
  }
  const Eigen::VectorXd& x() const { return x_; }
  const std::string& status() const { return status_; }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                    Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) override {
    n = param_.size();
    m = 0;
    nnz_jac_g = 0;
    nnz_h_lag = 0;
    index_style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index,
                       Ipopt::Number*, Ipopt::Number*) override {
    for (Ipopt::Index i = 0; i < n; ++i) {
      x_l[i] = param_.lower()[i];
      x_u[i] = param_.upper()[i];
    }
    return true;
  }
  bool get_starting_point(Ipopt::Index n, bool, Ipopt::Number* x, bool, Ipopt::Number*,
                          Ipopt::Number*, Ipopt::Index, bool, Ipopt::Number*) override {
    for (Ipopt::Index i = 0; i < n; ++i) x[i] = x_[i];
    return true;
  }
  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    f = Cost(Eigen::Map<const Eigen::VectorXd>(x, n));
    return std::isfinite(f);  // false: Ipopt shortens the step (outside the margin's barrier)
  }
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* grad) override {
    Eigen::VectorXd xp = Eigen::Map<const Eigen::VectorXd>(x, n);
    const double f0 = Cost(xp);
    if (!std::isfinite(f0)) return false;
    constexpr double kStep = 1e-6;  // log-gain units, i.e. a relative gain change of 1e-6
    for (Ipopt::Index i = 0; i < n; ++i) {
      const double xi = xp[i];
      xp[i] = xi + kStep;
      const double fp = Cost(xp);
      xp[i] = xi - kStep;
      const double fm = Cost(xp);
      xp[i] = xi;
      if (std::isfinite(fp) && std::isfinite(fm)) {
        grad[i] = (fp - fm) / (2.0 * kStep);
      } else if (std::isfinite(fp)) {
        grad[i] = (fp - f0) / kStep;
      } else if (std::isfinite(fm)) {
        grad[i] = (f0 - fm) / kStep;
      } else {
        return false;
      }
    }
    return true;
  }
  bool eval_g(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Number*) override {
    return true;
  }
  bool eval_jac_g(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Index,
                  Ipopt::Index*, Ipopt::Index*, Ipopt::Number*) override {
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Index,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    const Eigen::VectorXd final_x = Eigen::Map<const Eigen::VectorXd>(x, n);
    // Keep the start if Ipopt ends somewhere worse (e.g. after a failed restoration).
    if (Cost(final_x) <= Cost(x_)) x_ = final_x;
    switch (status) {
      case Ipopt::SUCCESS:
        status_ = "success";
        break;
      case Ipopt::MAXITER_EXCEEDED:
        status_ = "maximum iterations reached";
        break;
      case Ipopt::STOP_AT_ACCEPTABLE_POINT:
        status_ = "acceptable point";
        break;
      default:
        status_ = "ipopt status " + std::to_string(static_cast<int>(status));
    }
  }

 private:
  const DesignConfig& config_;
  const ScheduleParametrization& param_;
  Eigen::VectorXd x_;
  std::vector<double> masses_;
  std::string status_ = "not run";
};

}  // namespace

// ---------------------------------------------------------------------------------------------
ScheduleParametrization::ScheduleParametrization(const DesignConfig& config) : config_(config) {
  if (config.knots.empty()) throw std::invalid_argument("design: no mass knots");
  if (config.scenarios.empty()) throw std::invalid_argument("design: no scenarios");
  for (int g = 0; g < kNumKnotGains; ++g) {
    if (!config.gains[g].fixed) free_gains_.push_back(g);
  }
  km_free_ = !config.km.fixed;
  const int n = static_cast<int>(free_gains_.size() * config.knots.size()) + (km_free_ ? 1 : 0);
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
  }
}

Eigen::VectorXd ScheduleParametrization::Initial() const {
  Eigen::VectorXd x(size());
  int i = 0;
  for (size_t k = 0; k < config_.knots.size(); ++k) {
    for (int g : free_gains_) x[i++] = std::log(config_.gains[g].initial);
  }
  if (km_free_) x[i] = std::log(config_.km.initial);
  return x;
}

KnotGainSchedule ScheduleParametrization::ToSchedule(const Eigen::VectorXd& x) const {
  if (x.size() != size()) throw std::invalid_argument("design: decision vector has wrong size");
  std::vector<GainKnot> knots(config_.knots.size());
  const double km = km_free_ ? std::exp(x[size() - 1]) : config_.km.initial;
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
  }
  return x;
}

std::vector<std::string> ScheduleParametrization::Names() const {
  std::vector<std::string> names;
  for (double mass : config_.knots) {
    const std::string at = StrFormat("@%g", mass);
    for (int g : free_gains_) names.push_back(kKnotGainNames[g] + at);
  }
  if (km_free_) names.push_back("km");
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

std::vector<FlightCaseResult> FlyCases(const GainSchedule& schedule,
                                       const std::vector<Scenario>& scenarios,
                                       const std::vector<double>& masses, double log_period,
                                       int jobs) {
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
  std::vector<FlightCaseResult> results(cases.size());
  ParallelFor(static_cast<int>(cases.size()), jobs, [&](int i) {
    results[i] = FlyOne(schedule, *cases[i].scenario, cases[i].mass, log_period);
  });
  return results;
}

ScheduleEvaluation EvaluateSchedule(const GainSchedule& schedule, const DesignConfig& config,
                                    int jobs) {
  ScheduleEvaluation e;
  e.max_abscissa =
      MaxSpectralAbscissa(schedule, config.StabilityMasses(), CableLength(config), Gravity(config));
  e.stability_ok = e.max_abscissa <= -config.margin;
  if (!(e.max_abscissa < 0.0)) return e;  // unstable linear loop: not flown, infeasible
  e.cases = FlyCases(schedule, config.scenarios, config.masses, config.log_period, jobs);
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

DesignResult DesignGainSchedule(const DesignConfig& config, const DesignOptions& options) {
  const ScheduleParametrization param(config);
  const int jobs = ResolveJobs(options.jobs);
  Evaluator evaluator(config, param, jobs, options);
  DesignResult result;
  result.smooth_cost_start = result.smooth_cost = std::numeric_limits<double>::quiet_NaN();
  result.smooth_status = "not run";

  // Start point(s).
  Eigen::VectorXd x0 = param.Initial();
  if (config.start == "file") x0 = param.FromSchedule(*LoadGainSchedule(config.start_file));
  std::vector<Eigen::VectorXd> candidates = {x0};
  if (config.start == "smooth") {
    auto problem = Ipopt::SmartPtr<SmoothStageProblem>(new SmoothStageProblem(config, param, x0));
    result.smooth_cost_start = problem->Cost(x0);
    if (std::isfinite(result.smooth_cost_start)) {
      Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
      app->Options()->SetIntegerValue("print_level", 0);
      app->Options()->SetStringValue("sb", "yes");
      app->Options()->SetStringValue("hessian_approximation", "limited-memory");
      app->Options()->SetIntegerValue("max_iter", config.smooth_max_iterations);
      app->Options()->SetNumericValue("tol", 1e-6);
      if (app->Initialize() != Ipopt::Solve_Succeeded) {
        throw std::runtime_error("design: Ipopt failed to initialise");
      }
      app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(problem)));
      result.smooth_status = problem->status();
      result.smooth_cost = problem->Cost(problem->x());
      candidates.push_back(problem->x());
    } else {
      result.smooth_status = "skipped: the initial gains violate the margin";
    }
  }
  // The candidate with the best feasible objective starts the search (else the last one).
  evaluator.set_stage("start");
  Eigen::VectorXd x = candidates.back();
  double best_start = std::numeric_limits<double>::infinity();
  for (const Eigen::VectorXd& c : candidates) {
    const ScheduleEvaluation e = evaluator.Evaluate(c);
    if (e.feasible() && e.objective < best_start) {
      best_start = e.objective;
      x = c;
      result.start_evaluation = e;
    }
  }
  // None feasible: the last candidate (just evaluated, so this is the cached result).
  if (!std::isfinite(best_start)) result.start_evaluation = evaluator.Evaluate(x);
  const Eigen::VectorXd start = x;

  if (config.global_enabled) {
    evaluator.set_stage("global");
    nlopt::srand(static_cast<unsigned long>(config.seed));
    Eigen::VectorXd xg = x;
    RunNloptStage(nlopt::GN_ISRES, config.global_max_evaluations, 0.0, 0.0, param, &evaluator, &xg);
    if (evaluator.have_best()) x = evaluator.best_x();
  }
  if (config.local_max_evaluations > 0) {
    evaluator.set_stage("local");
    // COBYLA rounds, each restarted from the best feasible point with half the previous step:
    // COBYLA's merit function can keep it wandering just outside the thrust limit (a max over
    // flights, so not smooth), and a restart at the best feasible point brings it back.
    const int budget_end = evaluator.evaluations() + config.local_max_evaluations;
    double step = config.local_initial_step;
    int rounds = 0;
    while (evaluator.evaluations() < budget_end) {
      const int remaining = budget_end - evaluator.evaluations();
      const int round_budget = std::min(remaining, std::max(remaining / 2, 40));
      if (evaluator.have_best()) x = evaluator.best_x();
      result.local_status = RunNloptStage(nlopt::LN_COBYLA, round_budget, step,
                                          config.local_xtol_rel, param, &evaluator, &x);
      ++rounds;
      step *= 0.5;
      if (step < 1e-3 * config.local_initial_step) break;
    }
    result.local_status += " (" + std::to_string(rounds) + " COBYLA rounds)";
  } else {
    result.local_status = "not run";
  }

  result.evaluations = evaluator.evaluations();
  result.feasible = evaluator.have_best();
  result.x = result.feasible ? evaluator.best_x() : start;
  result.schedule = std::make_unique<KnotGainSchedule>(param.ToSchedule(result.x));
  result.evaluation = result.feasible ? evaluator.best() : result.start_evaluation;
  return result;
}

}  // namespace slung
