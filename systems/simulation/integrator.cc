#include "systems/simulation/integrator.h"

#include <cmath>

#include "systems/simulation/simulation_error.h"

namespace slung {

Integrator::Integrator(const System& system, Context* context)
    : system_(system), context_(context) {
  system.ValidateContext(*context);
  if (!context->is_root()) throw std::invalid_argument("Integrator needs a root context");
  scratch_xdot_.resize(system.num_continuous_states());
}

Integrator::~Integrator() = default;

void Integrator::Reset() {
  pending_failure_ = nullptr;
  pending_cause_.clear();
  ++stats_.reinitializations;
  DoReset();
}

double Integrator::Step(double t_target, double t_stop) {
  if (t_stop < t_target) t_stop = t_target;
  if (system_.num_continuous_states() == 0) {
    context_->SetTime(t_target);
    return t_target;
  }
  const double t = DoStep(t_target, t_stop);
  const auto x = context_->get_continuous_state();
  if (!x.allFinite()) {
    int bad = 0;
    while (bad < x.size() && std::isfinite(x[bad])) ++bad;
    throw SimulationError(t, "state became non-finite (entry " + std::to_string(bad) + ")");
  }
  return t;
}

bool Integrator::EvalDerivatives(double t, const double* x, double* xdot) noexcept {
  try {
    ++stats_.rhs_evaluations;
    context_->SetTimeAndContinuousState(t, x);
    Eigen::Map<Eigen::VectorXd> out(xdot, system_.num_continuous_states());
    system_.CalcTimeDerivatives(*context_, out);
    if (!out.allFinite()) {
      if (!pending_failure_) {
        pending_cause_ = "the right-hand side is not finite (NaN or Inf in the derivative)";
        pending_failure_ = std::make_exception_ptr(SimulationError(t, pending_cause_));
      }
      return false;
    }
    return true;
  } catch (...) {
    if (!pending_failure_) pending_failure_ = std::current_exception();
    return false;
  }
}

void Integrator::RethrowPendingFailure(double t) {
  if (!pending_failure_) return;
  std::exception_ptr failure = pending_failure_;
  pending_failure_ = nullptr;
  try {
    std::rethrow_exception(failure);
  } catch (const SimulationError&) {
    throw;
  } catch (const std::exception& e) {
    throw SimulationError(t, std::string("the right-hand side threw: ") + e.what());
  }
}

}  // namespace slung
