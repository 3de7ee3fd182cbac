#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "systems/simulation/cvode_integrator.h"
#include "systems/simulation/integrator.h"
#include "systems/simulation/simulation_error.h"

namespace slung {

/// How the Simulator integrates: which integrator and its settings.
struct SimulatorConfig {
  enum class Integrator { kCvodeAdams, kCvodeBdf, kRungeKutta4 };
  Integrator integrator = Integrator::kCvodeAdams;
  double relative_tolerance = 1e-6;
  double absolute_tolerance = 1e-8;
  long max_steps = 100000;
  double max_step_size = 0.0;
  double rk4_step_size = 1e-3;
  /// A witness function that fires again sooner than this after its previous event (or at the
  /// same time) stops the run with a SimulationError: chattering (Zeno) behaviour, s (>= 0).
  /// Intervals below 1e-10·max(1, |t|) s always count as chattering, even with 0 here.
  double min_event_interval = 1e-4;
};

/// One witness-function event the Simulator applied.
struct WitnessEventRecord {
  double time;              ///< s, the localised crossing
  std::string description;  ///< "<system>: <witness description>"
};

/// Advances a System through time: owns the root Context and an Integrator, fires periodic
/// discrete updates and publishes at exactly t = offset + k * period (re-initialising the
/// integrator after each discrete update) and at each breakpoint the systems declare
/// (LeafSystem::DeclareBreakpoint), localises witness-function crossings (CVODE root
/// finding, or bisection for RK4), applies their handlers at the crossing time and restarts the
/// integrator, checks the system's invariants after every step (an accepted step, or the
/// interpolated state at an output time) and calls an optional monitor there, never inside the
/// solver's right-hand side.
class Simulator {
 public:
  explicit Simulator(const System& system, std::unique_ptr<Context> context = nullptr,
                     const SimulatorConfig& config = {});
  ~Simulator();

  const System& system() const { return system_; }
  const Context& get_context() const { return *context_; }
  /// Mutable access before Initialize() (initial conditions, parameters, fixed inputs).
  Context& get_mutable_context() { return *context_; }

  /// Replaces the integrator (default: from the config).
  void set_integrator(std::unique_ptr<Integrator> integrator);
  Integrator& integrator() { return *integrator_; }
  const Integrator& integrator() const { return *integrator_; }

  /// Called with the context after every integrator step and after every event that changed it
  /// (not after a publish alone, which leaves the context as the step left it).
  void set_monitor(std::function<void(const Context&)> monitor) { monitor_ = std::move(monitor); }

  /// Fires the events due at the initial time and starts the integrator.
  void Initialize();
  /// Advances to `t_final`. Throws SimulationError (with the simulated time) on failure.
  /// Changes made to the context between calls (state, parameters such as the payload mass,
  /// fixed inputs) are noticed and restart the integrator from the changed context.
  void AdvanceTo(double t_final);

  const IntegratorStatistics& statistics() const { return integrator_->statistics(); }
  /// Every witness event applied so far, in order.
  const std::vector<WitnessEventRecord>& witness_events() const { return witness_events_; }

 private:
  // Collects the witness functions and hands their guards to the integrator; forgets when
  // each last fired.
  void InitializeWitnesses();
  // Collects the witness functions armed now (after an event or any other change of mode) and,
  // if that set changed, hands its guards to the integrator.
  void RefreshWitnesses();
  // RefreshWitnesses, then restarts the integrator from the context.
  void RestartIntegrator();
  // Hands the guards of witnesses_ to the integrator.
  void SetIntegratorGuards();
  // Fires the witnesses whose guard is exactly zero at the initial time and moving into their
  // trigger direction (CVODE never reports a root at its initial time).
  void FireInitialWitnesses();
  // Applies the handlers of the witnesses marked in `crossed` at the current time.
  void ApplyWitnessEvents(const std::vector<char>& crossed);
  // Fires the events whose next time is t; returns true if a discrete update fired.
  bool FireEventsDueAt(double t);
  double NextEventTime(bool discrete_only) const;
  void CheckAndMonitor();
  // Stops the run if a step of positive length left the continuous state bit-for-bit unchanged
  // although its rate should have moved it by more than rounding: all precision is lost.
  void CheckStateAdvanced(double t_before);

  const System& system_;
  std::unique_ptr<Context> context_;
  std::unique_ptr<Integrator> integrator_;
  std::function<void(const Context&)> monitor_;
  double min_event_interval_;
  std::vector<BoundWitness> witnesses_;  // the armed ones, in collection order
  std::vector<BoundWitness> armed_;      // RefreshWitnesses' scratch
  // Time of each witness's previous event, by (leaf, witness index): kept while the armed set
  // changes, so the chattering check sees a witness disarmed and re-armed in between.
  std::map<std::pair<const LeafSystem*, int>, double> last_fired_;
  std::vector<WitnessEventRecord> witness_events_;
  std::vector<PeriodicEvent> events_;
  std::vector<long> next_k_;  // next firing of event i is at offset + next_k_[i] * period
  std::vector<Eigen::VectorXd> next_discrete_;
  std::vector<double> breakpoints_;  // the systems' breakpoints, sorted, distinct
  size_t next_breakpoint_ = 0;       // first breakpoint not yet passed
  Eigen::VectorXd previous_state_;   // the continuous state before the last step
  Eigen::VectorXd rate_scratch_;     // its time derivative, when checked
  bool initialized_ = false;
  int64_t last_change_count_ = -1;     // context's change count when AdvanceTo last returned
  int64_t checked_change_count_ = -1;  // context's change count at the last CheckAndMonitor
};

/// Creates the integrator described by `config` for `system` and `context`.
std::unique_ptr<Integrator> MakeIntegrator(const System& system, Context* context,
                                           const SimulatorConfig& config);

}  // namespace slung
