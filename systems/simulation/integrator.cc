#include "systems/simulation/integrator.h"

#include <cmath>
#include <stdexcept>

#include "systems/simulation/simulation_error.h"

namespace slung {
namespace {

// Keeps the first failure of a solver callback, which must not throw through C code: a
// non-finite value (cause given) or the exception in flight (cause null).
bool RecordFailure(std::exception_ptr* pending, std::string* pending_cause, double t,
                   const char* cause) {
  if (*pending) return false;
  if (cause == nullptr) {
    *pending = std::current_exception();
  } else {
    *pending_cause = cause;
    *pending = std::make_exception_ptr(SimulationError(t, *pending_cause));
  }
  return false;
}

}  // namespace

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

void Integrator::SetWitnessGuards(std::vector<WitnessDirection> directions,
                                  GuardFunction evaluate) {
  if (!directions.empty() && !evaluate) {
    throw std::invalid_argument("SetWitnessGuards: guards without a guard function");
  }
  guard_directions_ = std::move(directions);
  guard_function_ = std::move(evaluate);
  crossed_.assign(guard_directions_.size(), 0);
  stopped_at_crossing_ = false;
  DoSetWitnessGuards();
}

bool Integrator::EvalGuards(double t, const double* x, double* values) noexcept {
  try {
    context_->SetTimeAndContinuousState(t, x);
    guard_function_(*context_, values);
    for (int i = 0; i < num_guards(); ++i) {
      if (!std::isfinite(values[i])) {
        return RecordFailure(&pending_failure_, &pending_cause_, t,
                             "a witness function is not finite");
      }
    }
    return true;
  } catch (...) {
    return RecordFailure(&pending_failure_, &pending_cause_, t, nullptr);
  }
}

double Integrator::Step(double t_target, double t_stop) {
  if (t_stop < t_target) t_stop = t_target;
  stopped_at_crossing_ = false;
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
      return RecordFailure(&pending_failure_, &pending_cause_, t,
                           "the right-hand side is not finite (NaN or Inf in the derivative)");
    }
    return true;
  } catch (...) {
    return RecordFailure(&pending_failure_, &pending_cause_, t, nullptr);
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
