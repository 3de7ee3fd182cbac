#include "design/gain_schedule_optimizer.h"

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <stdexcept>

#include "common/parallel_for.h"
#include "config/gain_schedule_yaml.h"
#include "design/design_constraints.h"

namespace slung {
namespace {

// The objective value COBYLA sees for a point that could not be flown (unstable linear loop
// or a failed simulation); finite so COBYLA's linear models stay defined, far above any IAE
// of a flyable schedule, and always reported infeasible through the constraints.
constexpr double kPenaltyObjective = 1e4;

double CableLength(const DesignConfig& c) { return c.scenarios.front().vehicle.cable_length; }
double Gravity(const DesignConfig& c) { return c.scenarios.front().vehicle.gravity; }

// ---------------------------------------------------------------------------------------------
// Evaluation bookkeeping shared by the NLopt stages: caches the last point (NLopt asks for the
// objective and then each constraint at the same x) and keeps the best feasible point.
class Evaluator {
 public:
  Evaluator(const DesignConfig& config, const ScheduleParametrization& param, int jobs,
            const DesignOptions& options)
      : config_(config),
        param_(param),
        jobs_(jobs),
        options_(options),
        constraints_(config, jobs) {}

  const ScheduleEvaluation& Evaluate(const Eigen::VectorXd& x) {
    if (have_last_ && x == last_x_) return last_;
    const DisturbanceEstimatorParameters disturbance = param_.ToDisturbance(x);
    last_ = EvaluateSchedule(param_.ToSchedule(x), config_, jobs_, &constraints_, &disturbance,
                             case_work_);
    if (!last_.cases.empty()) {
      case_work_.clear();
      for (const FlightCaseResult& c : last_.cases) case_work_.push_back(c.work);
    }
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
      for (const ConstraintValue& c : last_.constraints) {
        if (p.worst_constraint.empty() || c.value > p.worst_constraint_value) {
          p.worst_constraint = c.name;
          p.worst_constraint_value = c.value;
        }
      }
      p.best_objective = best_.objective;
      p.have_feasible = have_best_;
      options_.progress(p);
    }
    return last_;
  }

  double Objective(const Eigen::VectorXd& x) {
    const ScheduleEvaluation& e = Evaluate(x);
    if (feasibility_) return Violation(x);
    return std::isfinite(e.objective) ? e.objective : kPenaltyObjective;
  }
  // Σ of the positive parts of every constraint, in the constraints' own units: 0 exactly when
  // x is feasible. The feasibility phase minimises it.
  double Violation(const Eigen::VectorXd& x) {
    double v = std::max(0.0, StabilityConstraint(x)) + std::max(0.0, ThrustConstraint(x));
    for (int i = 0; i < further_constraints(); ++i) v += std::max(0.0, FurtherConstraint(x, i));
    return v;
  }
  void set_feasibility(bool on) { feasibility_ = on; }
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

  // The further constraint `index` (DesignConstraints::names() order), in its own units.
  double FurtherConstraint(const Eigen::VectorXd& x, int index) {
    return Evaluate(x).constraints.at(index).value;
  }
  int further_constraints() const { return static_cast<int>(constraints_.names().size()); }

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
  DesignConstraints constraints_;
  bool feasibility_ = false;
  std::string stage_ = "start";
  int evaluations_ = 0;
  bool have_last_ = false;
  Eigen::VectorXd last_x_;
  ScheduleEvaluation last_;
  // Each flight's work in the last evaluation that flew: neighbouring points fly alike, so the
  // next evaluation starts its flights longest first by these.
  std::vector<double> case_work_;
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

// NLopt's data pointer for one further constraint.
struct FurtherConstraintData {
  Evaluator* evaluator;
  int index;
};
double NloptFurther(unsigned n, const double* x, double*, void* data) {
  const auto* d = static_cast<const FurtherConstraintData*>(data);
  return d->evaluator->FurtherConstraint(Eigen::Map<const Eigen::VectorXd>(x, n), d->index);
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
// With `feasibility`, the objective is the evaluator's violation, unconstrained, and the stage
// stops at the first feasible point (violation 0).
std::string RunNloptStage(nlopt::algorithm algorithm, int max_evaluations, double initial_step,
                          double xtol_rel, const ScheduleParametrization& param,
                          Evaluator* evaluator, Eigen::VectorXd* x, bool feasibility = false) {
  const unsigned n = static_cast<unsigned>(param.size());
  nlopt::opt opt(algorithm, n);
  opt.set_lower_bounds(std::vector<double>(param.lower().data(), param.lower().data() + n));
  opt.set_upper_bounds(std::vector<double>(param.upper().data(), param.upper().data() + n));
  opt.set_min_objective(NloptObjective, evaluator);
  std::vector<FurtherConstraintData> further;
  if (feasibility) {
    // NLopt stops when f < stopval, strictly: with 0 the phase never stopped at a feasible
    // point (violation exactly 0) and spent the whole budget there.
    opt.set_stopval(std::numeric_limits<double>::min());
  } else {
    opt.add_inequality_constraint(NloptStability, evaluator, 0.0);
    opt.add_inequality_constraint(NloptThrust, evaluator, 0.0);
    for (int i = 0; i < evaluator->further_constraints(); ++i) further.push_back({evaluator, i});
    for (FurtherConstraintData& d : further) opt.add_inequality_constraint(NloptFurther, &d, 0.0);
  }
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
                     Eigen::VectorXd start, int jobs)
      : config_(config), param_(param), x_(std::move(start)), jobs_(jobs) {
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
    const Eigen::VectorXd x0 = Eigen::Map<const Eigen::VectorXd>(x, n);
    constexpr double kStep = 1e-6;  // log-gain units, i.e. a relative gain change of 1e-6
    // The 2n + 1 costs are independent, so they run on the design's threads; each is the same
    // pure function of its point, so the gradient does not depend on the thread count.
    std::vector<double> costs(2 * n + 1);
    ParallelFor(2 * n + 1, jobs_, [&](int k) {
      Eigen::VectorXd xk = x0;
      if (k > 0) xk[(k - 1) / 2] += (k % 2 == 1) ? kStep : -kStep;
      costs[k] = Cost(xk);
    });
    const double f0 = costs[0];
    if (!std::isfinite(f0)) return false;
    for (Ipopt::Index i = 0; i < n; ++i) {
      const double fp = costs[2 * i + 1];
      const double fm = costs[2 * i + 2];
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
  int jobs_;
  std::vector<double> masses_;
  std::string status_ = "not run";
};

}  // namespace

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
    auto problem =
        Ipopt::SmartPtr<SmoothStageProblem>(new SmoothStageProblem(config, param, x0, jobs));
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
    // From an infeasible start COBYLA's merit function can trade a lower objective for a
    // persistent violation (seen with the rotor and reference constraints), so a feasibility
    // phase first minimises the violation alone and stops at the first feasible point; it may
    // use the whole budget, since COBYLA's first n + 1 evaluations only build its simplex.
    std::string feasibility;
    if (!evaluator.have_best()) {
      evaluator.set_stage("feasibility");
      evaluator.set_feasibility(true);
      RunNloptStage(nlopt::LN_COBYLA, static_cast<int>(config.local_max_evaluations), step,
                    config.local_xtol_rel, param, &evaluator, &x, /*feasibility=*/true);
      evaluator.set_feasibility(false);
      evaluator.set_stage("local");
      feasibility = evaluator.have_best() ? "feasibility phase reached a feasible point; "
                                          : "feasibility phase found no feasible point; ";
    }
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
    result.local_status =
        feasibility + result.local_status + " (" + std::to_string(rounds) + " COBYLA rounds)";
  } else {
    result.local_status = "not run";
  }

  result.evaluations = evaluator.evaluations();
  result.feasible = evaluator.have_best();
  result.x = result.feasible ? evaluator.best_x() : start;
  result.schedule = std::make_unique<KnotGainSchedule>(param.ToSchedule(result.x));
  result.disturbance = param.ToDisturbance(result.x);
  result.evaluation = result.feasible ? evaluator.best() : result.start_evaluation;
  return result;
}

}  // namespace slung
