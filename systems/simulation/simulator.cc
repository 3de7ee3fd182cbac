#include "systems/simulation/simulator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "systems/framework/leaf_system.h"
#include "systems/simulation/runge_kutta4_integrator.h"

namespace slung {

std::unique_ptr<Integrator> MakeIntegrator(const System& system, Context* context,
                                           const SimulatorConfig& config) {
  if (config.integrator == SimulatorConfig::Integrator::kRungeKutta4) {
    return std::make_unique<RungeKutta4Integrator>(system, context, config.rk4_step_size);
  }
  CvodeOptions options;
  options.method = config.integrator == SimulatorConfig::Integrator::kCvodeBdf
                       ? CvodeOptions::Method::kBdf
                       : CvodeOptions::Method::kAdams;
  options.relative_tolerance = config.relative_tolerance;
  options.absolute_tolerance = config.absolute_tolerance;
  options.max_steps = config.max_steps;
  options.max_step_size = config.max_step_size;
  return std::make_unique<CvodeIntegrator>(system, context, options);
}

Simulator::Simulator(const System& system, std::unique_ptr<Context> context,
                     const SimulatorConfig& config)
    : system_(system), context_(context ? std::move(context) : system.CreateDefaultContext()) {
  system_.ValidateContext(*context_);
  integrator_ = MakeIntegrator(system_, context_.get(), config);
}

Simulator::~Simulator() = default;

void Simulator::set_integrator(std::unique_ptr<Integrator> integrator) {
  if (integrator == nullptr) throw std::invalid_argument("set_integrator: null integrator");
  integrator_ = std::move(integrator);
  if (initialized_) integrator_->Reset();
}

namespace {

double EventTime(const PeriodicEvent& e, long k) {
  return e.offset + static_cast<double>(k) * e.period;
}

}  // namespace

void Simulator::Initialize() {
  events_.clear();
  system_.CollectPeriodicEvents(context_.get(), &events_);
  next_k_.assign(events_.size(), 0);
  next_discrete_.resize(events_.size());
  const double t0 = context_->get_time();
  for (size_t i = 0; i < events_.size(); ++i) {
    const PeriodicEvent& e = events_[i];
    long k = (t0 > e.offset) ? static_cast<long>(std::floor((t0 - e.offset) / e.period)) : 0;
    while (EventTime(e, k) < t0 - 1e-9 * e.period) ++k;
    next_k_[i] = k;
    if (e.kind == PeriodicEvent::Kind::kDiscreteUpdate) {
      next_discrete_[i].resize(e.context->get_discrete_state().size());
    }
  }
  initialized_ = true;
  FireEventsDueAt(t0);
  integrator_->Reset();
  CheckAndMonitor();
}

double Simulator::NextEventTime(bool discrete_only) const {
  double t = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < events_.size(); ++i) {
    if (discrete_only && events_[i].kind != PeriodicEvent::Kind::kDiscreteUpdate) continue;
    t = std::min(t, EventTime(events_[i], next_k_[i]));
  }
  return t;
}

bool Simulator::FireEventsDueAt(double t) {
  // Discrete updates first, all computed from the same pre-update context, then applied;
  // publishes afterwards see the updated state.
  bool any_discrete = false;
  for (size_t i = 0; i < events_.size(); ++i) {
    const PeriodicEvent& e = events_[i];
    if (e.kind != PeriodicEvent::Kind::kDiscreteUpdate) continue;
    if (EventTime(e, next_k_[i]) > t + 1e-9 * e.period) continue;
    e.system->CalcDiscreteUpdate(*e.context, e.index, &next_discrete_[i]);
    any_discrete = true;
  }
  if (any_discrete) {
    for (size_t i = 0; i < events_.size(); ++i) {
      const PeriodicEvent& e = events_[i];
      if (e.kind != PeriodicEvent::Kind::kDiscreteUpdate) continue;
      if (EventTime(e, next_k_[i]) > t + 1e-9 * e.period) continue;
      e.context->get_mutable_discrete_state() = next_discrete_[i];
      ++next_k_[i];
    }
  }
  for (size_t i = 0; i < events_.size(); ++i) {
    const PeriodicEvent& e = events_[i];
    if (e.kind != PeriodicEvent::Kind::kPublish) continue;
    if (EventTime(e, next_k_[i]) > t + 1e-9 * e.period) continue;
    e.system->Publish(*e.context, e.index);
    ++next_k_[i];
  }
  return any_discrete;
}

void Simulator::CheckAndMonitor() {
  std::string problem = system_.CheckInvariants(*context_);
  if (!problem.empty()) throw SimulationError(context_->get_time(), problem);
  if (monitor_) monitor_(*context_);
}

void Simulator::AdvanceTo(double t_final) {
  if (!std::isfinite(t_final)) throw std::invalid_argument("AdvanceTo: non-finite time");
  if (!initialized_) {
    Initialize();
  } else if (context_->change_count() != last_change_count_) {
    integrator_->Reset();  // the caller changed the context: CVODE's history no longer applies
    CheckAndMonitor();
  }
  if (t_final < context_->get_time()) {
    throw std::invalid_argument("AdvanceTo: t_final is before the current time");
  }
  while (context_->get_time() < t_final) {
    const double t_discrete = NextEventTime(true);
    const double t_event = NextEventTime(false);
    const double t_target = std::min(t_final, t_event);
    const double t_stop = std::min(t_final, t_discrete);
    while (context_->get_time() < t_target) {
      integrator_->Step(t_target, t_stop);
      CheckAndMonitor();
    }
    if (t_event <= t_target) {
      if (FireEventsDueAt(t_target)) integrator_->Reset();
      CheckAndMonitor();
    }
  }
  last_change_count_ = context_->change_count();
}

}  // namespace slung
