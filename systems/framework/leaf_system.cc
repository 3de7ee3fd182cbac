#include "systems/framework/leaf_system.h"

#include <cmath>
#include <stdexcept>

namespace slung {

LeafSystem::~LeafSystem() = default;

void LeafSystem::DeclareContinuousState(const Eigen::VectorXd& initial_value) {
  default_continuous_state_ = initial_value;
  set_num_continuous_states(static_cast<int>(initial_value.size()));
}

void LeafSystem::DeclareDiscreteState(const Eigen::VectorXd& initial_value) {
  default_discrete_state_ = initial_value;
}

void LeafSystem::DeclareNumericParameters(const Eigen::VectorXd& default_value) {
  default_parameters_ = default_value;
}

int LeafSystem::DeclareRecording(int width, std::vector<std::string> labels) {
  recordings_.emplace_back(width, std::move(labels));
  return static_cast<int>(recordings_.size()) - 1;
}

const CacheEntry& LeafSystem::AddCacheEntry(std::string description, int size, VectorCalc calc) {
  if (size < 0) {
    throw std::invalid_argument("'" + name() + "': negative size for cache entry " + description);
  }
  cache_entries_.push_back(
      std::make_unique<CacheEntry>(this, num_cache_entries(), std::move(description), size));
  cache_calcs_.push_back(std::move(calc));
  return *cache_entries_.back();
}

void LeafSystem::AddPeriodicEvent(PeriodicEvent::Kind kind, double period, double offset) {
  if (!(period > 0.0) || !std::isfinite(period) || !(offset >= 0.0) || !std::isfinite(offset)) {
    throw std::invalid_argument("'" + name() +
                                "': periodic event needs period > 0 and offset >= 0");
  }
  int index = 0;
  for (const auto& e : events_) index += (e.kind == kind);
  events_.push_back({kind, period, offset, index});
}

void LeafSystem::CalcDiscreteUpdate(const Context& context, int index,
                                    Eigen::VectorXd* next) const {
  ValidateContext(context);
  *next = context.get_discrete_state();
  discrete_updates_.at(index)(context, next);
  if (next->size() != num_discrete_states()) {
    throw std::logic_error("'" + name() + "': discrete update changed the state size");
  }
}

void LeafSystem::Publish(const Context& context, int index) const {
  ValidateContext(context);
  publishes_.at(index)(context);
}

void LeafSystem::DoCalcTimeDerivatives(const Context&,
                                       Eigen::Ref<Eigen::VectorXd> derivatives) const {
  if (derivatives.size() != 0) {
    throw std::logic_error("'" + name() +
                           "' declares continuous state but does not override "
                           "DoCalcTimeDerivatives");
  }
}

std::string LeafSystem::DoCheckInvariants(const Context&) const { return {}; }

std::unique_ptr<Context> LeafSystem::DoCreateContext(Context* root, Context* parent, int index,
                                                     double* xc_storage) const {
  auto c = MakeContext(root, parent, index, xc_storage);
  Eigen::Map<Eigen::VectorXd>(c->xc_, c->num_xc_) = default_continuous_state_;
  c->xd_ = default_discrete_state_;
  c->params_ = default_parameters_;
  c->recordings_.reserve(recordings_.size());
  for (const auto& [width, labels] : recordings_) c->recordings_.emplace_back(width, labels);
  c->cache_values_.reserve(cache_entries_.size());
  for (const auto& e : cache_entries_) c->cache_values_.push_back(Eigen::VectorXd::Zero(e->size()));
  c->cache_epoch_.assign(cache_entries_.size(), -1);
  return c;
}

void LeafSystem::DoCollectPeriodicEvents(Context* context,
                                         std::vector<PeriodicEvent>* events) const {
  for (const auto& e : events_) {
    events->push_back({e.kind, e.period, e.offset, this, context, e.index});
  }
}

void LeafSystem::DoCollectWitnessFunctions(Context* context,
                                           std::vector<BoundWitness>* witnesses) const {
  for (int i = 0; i < num_witness_functions(); ++i) {
    if (!witnesses_[i].armed || witnesses_[i].armed(*context)) {
      witnesses->push_back({this, context, i});
    }
  }
}

void LeafSystem::DeclareBreakpoint(double time) {
  if (!std::isfinite(time)) {
    throw std::invalid_argument("system '" + name() + "': a breakpoint must be a finite time");
  }
  breakpoints_.push_back(time);
}

void LeafSystem::DoCollectBreakpoints(std::vector<double>* times) const {
  times->insert(times->end(), breakpoints_.begin(), breakpoints_.end());
}

void LeafSystem::HandleWitness(Context* context, int index) const {
  ValidateContext(*context);
  witnesses_.at(index).handler(context);
}

const Eigen::VectorXd& LeafSystem::DoEvalOutput(const Context& context, int index) const {
  return EvalOutputUnchecked(context, index);
}

void LeafSystem::ThrowNoCacheEntry(int index) const {
  throw std::out_of_range("'" + name() + "' has no cache entry " + std::to_string(index));
}

}  // namespace slung
