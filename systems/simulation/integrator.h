#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <exception>
#include <functional>
#include <string>
#include <vector>

#include "systems/framework/context.h"
#include "systems/framework/system.h"
#include "systems/framework/witness_function.h"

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

  /// Writes the guard values of the watched witness functions at the context's time and state.
  using GuardFunction = std::function<void(const Context& context, double* values)>;
  /// Watches `directions.size()` guards during Step: a step that crosses one (in its direction)
  /// ends at the localised crossing time instead, with the context at the crossing and
  /// stopped_at_crossing() true. With no guards (the default) nothing extra is done.
  void SetWitnessGuards(std::vector<WitnessDirection> directions, GuardFunction evaluate);
  int num_guards() const { return static_cast<int>(guard_directions_.size()); }
  /// Whether the last Step ended at a guard crossing, and which guards crossed there.
  bool stopped_at_crossing() const { return stopped_at_crossing_; }
  const std::vector<char>& crossed_guards() const { return crossed_; }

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

  /// Guard values at (t, x) into `values` (num_guards()); allocation-free. Returns false (and
  /// stores the cause) if a guard threw or is not finite.
  bool EvalGuards(double t, const double* x, double* values) noexcept;
  const std::vector<WitnessDirection>& guard_directions() const { return guard_directions_; }
  /// Subclasses report the end of a step at a crossing (`crossed` per guard) or a plain step.
  void SetCrossing(bool stopped) { stopped_at_crossing_ = stopped; }
  std::vector<char>& mutable_crossed() { return crossed_; }

 private:
  virtual void DoReset() = 0;
  virtual double DoStep(double t_target, double t_stop) = 0;
  // Called when the set of guards changes (CVODE registers its root functions here).
  virtual void DoSetWitnessGuards() {}

  const System& system_;
  Context* context_;
  IntegratorStatistics stats_;
  Eigen::VectorXd scratch_xdot_;
  std::exception_ptr pending_failure_;
  std::string pending_cause_;
  std::vector<WitnessDirection> guard_directions_;
  GuardFunction guard_function_;
  std::vector<char> crossed_;
  bool stopped_at_crossing_ = false;
};

}  // namespace slung
