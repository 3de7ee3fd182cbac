#pragma once

#include <functional>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "systems/framework/cache_entry.h"
#include "systems/framework/system.h"

namespace slung {

/// A System with its own equations. Subclasses declare, in their constructor, the continuous
/// state (with its initial value), discrete state, numeric parameters, input ports, cache
/// entries and output ports (member-function callbacks; outputs with an explicit
/// direct-feedthrough flag) and periodic events, and override DoCalcTimeDerivatives when they
/// have continuous state.
class LeafSystem : public System {
 public:
  ~LeafSystem() override;

  int num_discrete_states() const { return static_cast<int>(default_discrete_state_.size()); }
  int num_numeric_parameters() const { return static_cast<int>(default_parameters_.size()); }
  const Eigen::VectorXd& default_continuous_state() const { return default_continuous_state_; }

  /// Fires discrete update `index` at `context`: next state computed from the current one.
  void CalcDiscreteUpdate(const Context& context, int index, Eigen::VectorXd* next) const;
  /// Fires publish event `index` at `context`.
  void Publish(const Context& context, int index) const;

  int num_witness_functions() const { return static_cast<int>(witnesses_.size()); }
  /// "<system name>: <description>" of witness `index`, for messages and event records.
  const std::string& witness_description(int index) const { return witnesses_.at(index).label; }
  WitnessDirection witness_direction(int index) const { return witnesses_.at(index).direction; }
  /// The guard value g(context) of witness `index`. Allocation-free: it sits on CVODE's
  /// root-function path.
  double CalcWitnessValue(const Context& context, int index) const {
    if (context.system_ != this) ValidateContext(context);
    return witnesses_[index].guard(context);
  }
  /// Applies the event handler of witness `index` to `context` (this leaf's context); the
  /// handler may change continuous, discrete state and parameters.
  void HandleWitness(Context* context, int index) const;

  int num_cache_entries() const { return static_cast<int>(cache_entries_.size()); }
  const CacheEntry& get_cache_entry(int index) const { return *cache_entries_.at(index); }
  /// The value of cache entry `index` in `context`, computed if the context changed since it
  /// was last computed (CacheEntry::Eval).
  const Eigen::VectorXd& EvalCacheEntry(const Context& context, int index) const {
    if (context.system_ != this) ValidateContext(context);
    if (index < 0 || index >= num_cache_entries()) ThrowNoCacheEntry(index);
    return EvalCached(context, cache_calcs_[index], &context.cache_values_[index],
                      &context.cache_epoch_[index]);
  }

  /// Output `index` in `context` (this leaf's own context, unchecked): the cached value, or
  /// computed now if the context changed since. The connected inputs' path (InputPort::Eval).
  const Eigen::VectorXd& EvalOutputUnchecked(const Context& context, int index) const {
    return EvalCached(context, output_calcs_[index], &context.output_cache_[index],
                      &context.output_epoch_[index]);
  }

 protected:
  /// Computes a vector value from a context into an output that arrives sized.
  using VectorCalc = std::function<void(const Context&, Eigen::VectorXd*)>;

  explicit LeafSystem(std::string name) : System(std::move(name)) {}

  void DeclareContinuousState(const Eigen::VectorXd& initial_value);
  void DeclareDiscreteState(const Eigen::VectorXd& initial_value);
  void DeclareNumericParameters(const Eigen::VectorXd& default_value);
  /// Declares a per-context recording (a TimeSeries of `width` columns); returns its index.
  int DeclareRecording(int width, std::vector<std::string> labels = {});

  const InputPort& DeclareVectorInputPort(std::string name, int size) {
    return AddInputPort(std::move(name), size);
  }

  /// Declares an output computed by `calc(context, &value)`; `value` arrives sized.
  template <class S>
  const OutputPort& DeclareVectorOutputPort(std::string name, int size,
                                            void (S::*calc)(const Context&, Eigen::VectorXd*) const,
                                            DirectFeedthrough direct_feedthrough) {
    static_assert(std::is_base_of_v<LeafSystem, S>);
    const S* self = static_cast<const S*>(this);
    output_calcs_.emplace_back(
        [self, calc](const Context& c, Eigen::VectorXd* v) { (self->*calc)(c, v); });
    return AddOutputPort(std::move(name), size, direct_feedthrough);
  }

  /// Declares an output computed by any callable, e.g. a lambda that slices a cache entry.
  const OutputPort& DeclareVectorOutputPort(std::string name, int size, VectorCalc calc,
                                            DirectFeedthrough direct_feedthrough) {
    output_calcs_.push_back(std::move(calc));
    return AddOutputPort(std::move(name), size, direct_feedthrough);
  }

  /// Declares a cache entry of `size` computed by `calc(context, &value)` (`value` arrives
  /// sized); several outputs can share it so that `calc` runs once per context change.
  template <class S>
  const CacheEntry& DeclareCacheEntry(std::string description, int size,
                                      void (S::*calc)(const Context&, Eigen::VectorXd*) const) {
    static_assert(std::is_base_of_v<LeafSystem, S>);
    const S* self = static_cast<const S*>(this);
    return AddCacheEntry(
        std::move(description), size,
        [self, calc](const Context& c, Eigen::VectorXd* v) { (self->*calc)(c, v); });
  }

  /// Declares a discrete update at t = offset + k * period; `update(context, &next)` receives
  /// `next` initialised to the current discrete state.
  template <class S>
  void DeclarePeriodicDiscreteUpdateEvent(double period, double offset,
                                          void (S::*update)(const Context&, Eigen::VectorXd*)
                                              const) {
    const S* self = static_cast<const S*>(this);
    AddPeriodicEvent(PeriodicEvent::Kind::kDiscreteUpdate, period, offset);
    discrete_updates_.emplace_back(
        [self, update](const Context& c, Eigen::VectorXd* v) { (self->*update)(c, v); });
  }

  /// Declares a publish (read-only) event at t = offset + k * period.
  template <class S>
  void DeclarePeriodicPublishEvent(double period, double offset,
                                   void (S::*publish)(const Context&) const) {
    const S* self = static_cast<const S*>(this);
    AddPeriodicEvent(PeriodicEvent::Kind::kPublish, period, offset);
    publishes_.emplace_back([self, publish](const Context& c) { (self->*publish)(c); });
  }

  /// Declares a witness function: an event when `guard(context)` crosses zero in `direction`,
  /// handled by `handler(context)` at the crossing time (Drake's DeclareWitnessFunction with an
  /// unrestricted update). The simulator localises the crossing, applies the handler and
  /// restarts the integrator.
  template <class S>
  void DeclareWitnessFunction(std::string description, WitnessDirection direction,
                              double (S::*guard)(const Context&) const,
                              void (S::*handler)(Context*) const) {
    static_assert(std::is_base_of_v<LeafSystem, S>);
    const S* self = static_cast<const S*>(this);
    witnesses_.push_back({name() + ": " + std::move(description), direction,
                          [self, guard](const Context& c) { return (self->*guard)(c); },
                          [self, handler](Context* c) { (self->*handler)(c); }, nullptr});
  }
  /// As above, watched only while `armed(context)` holds: a witness that cannot fire in the
  /// context's current mode (a slack cable cannot slacken) is left out of the integrator's root
  /// finding until an event, a discrete update or a change to the context re-arms it (Drake's
  /// DoGetWitnessFunctions, which returns the witnesses of the current mode). Its guard must
  /// still be defined, and keep away from zero, while it is disarmed.
  template <class S>
  void DeclareWitnessFunction(std::string description, WitnessDirection direction,
                              double (S::*guard)(const Context&) const,
                              void (S::*handler)(Context*) const,
                              bool (S::*armed)(const Context&) const) {
    DeclareWitnessFunction(std::move(description), direction, guard, handler);
    const S* self = static_cast<const S*>(this);
    witnesses_.back().armed = [self, armed](const Context& c) { return (self->*armed)(c); };
  }

  /// Declares a breakpoint: a time at which an output of this system starts (or stops) to
  /// depend on time in a way the integrator cannot foresee from the state, e.g. the onset of a
  /// gust while everything rests in equilibrium. An error-controlled integrator sees nothing
  /// wrong in a step across such a time (the state's derivatives at the step's points can all
  /// vanish) and may step over the whole disturbance; the Simulator therefore ends a step at
  /// each breakpoint and restarts the integrator there, whose first step is then short.
  /// Throws std::invalid_argument unless `time` is finite.
  void DeclareBreakpoint(double time);

  /// Override when the system has continuous state.
  void DoCalcTimeDerivatives(const Context& context,
                             Eigen::Ref<Eigen::VectorXd> derivatives) const override;
  /// Override to report a physically invalid state ("" when valid).
  std::string DoCheckInvariants(const Context& context) const override;

 private:
  struct EventSpec {
    PeriodicEvent::Kind kind;
    double period;
    double offset;
    int index;
  };
  struct WitnessSpec {
    std::string label;
    WitnessDirection direction;
    std::function<double(const Context&)> guard;
    std::function<void(Context*)> handler;
    std::function<bool(const Context&)> armed;  // null: always watched
  };
  void AddPeriodicEvent(PeriodicEvent::Kind kind, double period, double offset);
  const CacheEntry& AddCacheEntry(std::string description, int size, VectorCalc calc);
  // Returns `*value`, first recomputing it with `calc` unless `*epoch` is the root's epoch.
  static const Eigen::VectorXd& EvalCached(const Context& context, const VectorCalc& calc,
                                           Eigen::VectorXd* value, int64_t* epoch) {
    if (*epoch != context.root_->epoch_) {
      calc(context, value);
      // Callbacks only read the context, so the epoch after the call is the one the value is
      // for.
      *epoch = context.root_->epoch_;
    }
    return *value;
  }
  [[noreturn]] void ThrowNoCacheEntry(int index) const;

  std::unique_ptr<Context> DoCreateContext(Context* root, Context* parent, int index,
                                           double* xc_storage) const final;
  void DoCollectPeriodicEvents(Context* context, std::vector<PeriodicEvent>* events) const final;
  void DoCollectWitnessFunctions(Context* context,
                                 std::vector<BoundWitness>* witnesses) const final;
  void DoCollectBreakpoints(std::vector<double>* times) const final;
  const Eigen::VectorXd& DoEvalOutput(const Context& context, int index) const final;

  Eigen::VectorXd default_continuous_state_;
  Eigen::VectorXd default_discrete_state_;
  Eigen::VectorXd default_parameters_;
  std::vector<std::pair<int, std::vector<std::string>>> recordings_;
  std::vector<VectorCalc> output_calcs_;
  std::vector<std::unique_ptr<CacheEntry>> cache_entries_;
  std::vector<VectorCalc> cache_calcs_;
  std::vector<VectorCalc> discrete_updates_;
  std::vector<std::function<void(const Context&)>> publishes_;
  std::vector<EventSpec> events_;
  std::vector<WitnessSpec> witnesses_;
  std::vector<double> breakpoints_;
};

}  // namespace slung
