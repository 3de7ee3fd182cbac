#pragma once

#include <cstdint>
#include <exception>
#include <string>

#include <Eigen/Dense>

#include "systems/framework/context.h"
#include "systems/framework/system.h"

namespace slung {

/// Counters accumulated over a whole simulation (across re-initialisations).
struct IntegratorStatistics {
  int64_t steps = 0;
  int64_t rhs_evaluations = 0;
  int64_t error_test_failures = 0;
  int64_t reinitializations = 0;
};

/// Advances a Context's continuous state in time. Integrators only touch the continuous state
/// and time; discrete events are the Simulator's business.
class Integrator {
 public:
  Integrator(const System& system, Context* context);
  virtual ~Integrator();
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;

  /// (Re)starts from the context's current time and continuous state, e.g. after a discrete
  /// update changed the right-hand side.
  void Reset();
  /// Takes one step towards `t_target`: on return the context holds the state at the new time,
  /// which never exceeds `t_target` (a step past it is interpolated back). The integrator never
  /// evaluates the right-hand side beyond `t_stop >= t_target`. Returns the new time.
  /// Throws SimulationError on failure.
  double Step(double t_target, double t_stop);

  const IntegratorStatistics& statistics() const { return stats_; }
  virtual std::string description() const = 0;

 protected:
  const System& system() const { return system_; }
  Context& context() { return *context_; }
  IntegratorStatistics& mutable_statistics() { return stats_; }

  /// dx/dt at (t, x) through the system, into `xdot`. Allocation-free. Returns false (and
  /// stores the cause) if the derivative is not finite or the system threw.
  bool EvalDerivatives(double t, const double* x, double* xdot) noexcept;
  /// Rethrows a failure stored by EvalDerivatives as a SimulationError at `t`, if any.
  void RethrowPendingFailure(double t);
  bool has_pending_failure() const { return static_cast<bool>(pending_failure_); }

 private:
  virtual void DoReset() = 0;
  virtual double DoStep(double t_target, double t_stop) = 0;

  const System& system_;
  Context* context_;
  IntegratorStatistics stats_;
  Eigen::VectorXd scratch_xdot_;
  std::exception_ptr pending_failure_;
  std::string pending_cause_;
};

}  // namespace slung
