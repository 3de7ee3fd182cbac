#include "systems/simulation/simulator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "common/string_format.h"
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
    : system_(system),
      context_(context ? std::move(context) : system.CreateDefaultContext()),
      min_event_interval_(config.min_event_interval) {
  system_.ValidateContext(*context_);
  if (!(config.min_event_interval >= 0.0) || !std::isfinite(config.min_event_interval)) {
    throw std::invalid_argument("Simulator: min_event_interval must be finite and >= 0");
  }
  integrator_ = MakeIntegrator(system_, context_.get(), config);
}

Simulator::~Simulator() = default;

void Simulator::set_integrator(std::unique_ptr<Integrator> integrator) {
  if (integrator == nullptr) throw std::invalid_argument("set_integrator: null integrator");
  integrator_ = std::move(integrator);
  if (initialized_) {
    InitializeWitnesses();
    integrator_->Reset();
  }
}

namespace {

// Relative time below which two events of one witness are not distinct (see ApplyWitnessEvents).
constexpr double kEventTimeResolution = 1e-10;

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
  breakpoints_.clear();
  system_.CollectBreakpoints(&breakpoints_);
  std::sort(breakpoints_.begin(), breakpoints_.end());
  breakpoints_.erase(std::unique(breakpoints_.begin(), breakpoints_.end()), breakpoints_.end());
  next_breakpoint_ = 0;
  initialized_ = true;
  witness_events_.clear();
  InitializeWitnesses();
  FireEventsDueAt(t0);
  RefreshWitnesses();  // the events may have changed the mode, and with it the armed set
  FireInitialWitnesses();
  RestartIntegrator();
  CheckAndMonitor();
}

void Simulator::InitializeWitnesses() {
  witnesses_.clear();
  system_.CollectWitnessFunctions(context_.get(), &witnesses_);
  last_fired_.clear();
  SetIntegratorGuards();
}

void Simulator::RefreshWitnesses() {
  armed_.clear();
  system_.CollectWitnessFunctions(context_.get(), &armed_);
  const auto same = [](const BoundWitness& a, const BoundWitness& b) {
    return a.system == b.system && a.context == b.context && a.index == b.index;
  };
  if (std::equal(armed_.begin(), armed_.end(), witnesses_.begin(), witnesses_.end(), same)) return;
  witnesses_.swap(armed_);
  SetIntegratorGuards();
}

void Simulator::RestartIntegrator() {
  RefreshWitnesses();
  integrator_->Reset();
}

void Simulator::SetIntegratorGuards() {
  if (witnesses_.empty()) {
    if (integrator_->num_guards() > 0) integrator_->SetWitnessGuards({}, nullptr);
    return;
  }
  std::vector<WitnessDirection> directions;
  for (const BoundWitness& w : witnesses_) {
    if (w.context->num_continuous_states() == 0 && system_.num_continuous_states() == 0) {
      throw std::logic_error("Simulator: witness '" + w.system->witness_description(w.index) +
                             "' in a system without continuous state");
    }
    directions.push_back(w.system->witness_direction(w.index));
  }
  integrator_->SetWitnessGuards(std::move(directions), [this](const Context&, double* g) {
    for (size_t i = 0; i < witnesses_.size(); ++i) {
      const BoundWitness& w = witnesses_[i];
      g[i] = w.system->CalcWitnessValue(*w.context, w.index);
    }
  });
}

void Simulator::FireInitialWitnesses() {
  if (witnesses_.empty()) return;
  const int n = system_.num_continuous_states();
  const double t0 = context_->get_time();
  const Eigen::VectorXd x0 = context_->get_continuous_state();
  std::vector<char> crossed(witnesses_.size(), 0);
  bool any_zero = false;
  for (size_t i = 0; i < witnesses_.size(); ++i) {
    const BoundWitness& w = witnesses_[i];
    crossed[i] = w.system->CalcWitnessValue(*w.context, w.index) == 0.0;
    any_zero = any_zero || crossed[i];
  }
  if (!any_zero) return;
  // A guard at exactly zero fires now if a short Euler probe moves it into its trigger side.
  Eigen::VectorXd xdot(n);
  system_.CalcTimeDerivatives(*context_, xdot);
  const double delta = 1e-8 * std::max(1.0, std::abs(t0));
  const Eigen::VectorXd probe = x0 + delta * xdot;
  context_->SetTimeAndContinuousState(t0 + delta, probe.data());
  for (size_t i = 0; i < witnesses_.size(); ++i) {
    if (!crossed[i]) continue;
    const BoundWitness& w = witnesses_[i];
    const double g = w.system->CalcWitnessValue(*w.context, w.index);
    const WitnessDirection d = w.system->witness_direction(w.index);
    crossed[i] = (d != WitnessDirection::kNegativeThenNonNegative && g < 0.0) ||
                 (d != WitnessDirection::kPositiveThenNonPositive && g > 0.0);
  }
  context_->SetTimeAndContinuousState(t0, x0.data());
  ApplyWitnessEvents(crossed);
}

void Simulator::ApplyWitnessEvents(const std::vector<char>& crossed) {
  const double t = context_->get_time();
  // Check every crossing first, so that a chattering run stops before any handler runs.
  for (size_t i = 0; i < witnesses_.size(); ++i) {
    if (!crossed[i]) continue;
    const BoundWitness& w = witnesses_[i];
    const auto fired = last_fired_.find({w.system, w.index});
    const double since =
        t - (fired != last_fired_.end() ? fired->second : -std::numeric_limits<double>::infinity());
    // Events closer than the time resolution of localisation (the RK4 bisection's 1e-13 s,
    // CVODE's ~100 ulp) are chattering whatever the configured interval: without this floor a
    // ball with e < 1 bounces forever at the accumulation point.
    const double floor = kEventTimeResolution * std::max(1.0, std::abs(t));
    if (since < std::max(min_event_interval_, floor)) {
      throw SimulationError(
          t, StrFormat("witness '%s' fired again %.3g s after its previous event (minimum "
                       "event interval %g s): chattering (Zeno) events",
                       w.system->witness_description(w.index).c_str(), since, min_event_interval_));
    }
  }
  // Handlers run in collection order, each on the state the previous ones left.
  for (size_t i = 0; i < witnesses_.size(); ++i) {
    if (!crossed[i]) continue;
    const BoundWitness& w = witnesses_[i];
    last_fired_[{w.system, w.index}] = t;
    witness_events_.push_back({t, w.system->witness_description(w.index)});
    w.system->HandleWitness(w.context, w.index);
  }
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
  checked_change_count_ = context_->change_count();
  std::string problem = system_.CheckInvariants(*context_);
  if (!problem.empty()) throw SimulationError(context_->get_time(), problem);
  if (monitor_) monitor_(*context_);
}

void Simulator::CheckStateAdvanced(double t_before) {
  const double h = context_->get_time() - t_before;
  const Eigen::Map<const Eigen::VectorXd> x = context_->get_continuous_state();  // no copy
  if (!(h > 0.0) || x.size() == 0 || x.size() != previous_state_.size()) return;
  if ((x.array() != previous_state_.array()).any()) return;  // the usual case: it moved
  // Every component is unchanged: rare enough to afford one derivative evaluation.
  rate_scratch_.resize(x.size());
  system_.CalcTimeDerivatives(*context_, rate_scratch_);
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double moved = h * std::abs(rate_scratch_[i]);
    const double ulp =
        std::nextafter(std::abs(x[i]), std::numeric_limits<double>::infinity()) - std::abs(x[i]);
    if (std::isfinite(moved) && moved > 8.0 * ulp) {
      throw SimulationError(
          context_->get_time(),
          StrFormat("the state stopped changing: over a step of %.3g s component %d of the "
                    "continuous state (%.6g) stayed bit-for-bit the same although its rate "
                    "%.3g should have moved it by %.3g; the numbers have lost all precision "
                    "(magnitudes too far apart, e.g. an extreme mass or gain)",
                    h, static_cast<int>(i), x[i], rate_scratch_[i], moved));
    }
  }
}

void Simulator::AdvanceTo(double t_final) {
  if (!std::isfinite(t_final)) throw std::invalid_argument("AdvanceTo: non-finite time");
  if (!initialized_) {
    Initialize();
  } else if (context_->change_count() != last_change_count_) {
    RestartIntegrator();  // the caller changed the context: CVODE's history no longer applies
    CheckAndMonitor();
  }
  if (t_final < context_->get_time()) {
    throw std::invalid_argument("AdvanceTo: t_final is before the current time");
  }
  while (context_->get_time() < t_final) {
    while (next_breakpoint_ < breakpoints_.size() &&
           breakpoints_[next_breakpoint_] <= context_->get_time()) {
      ++next_breakpoint_;
    }
    const double t_break = next_breakpoint_ < breakpoints_.size()
                               ? breakpoints_[next_breakpoint_]
                               : std::numeric_limits<double>::infinity();
    const double t_discrete = std::min(NextEventTime(true), t_break);
    const double t_event = std::min(NextEventTime(false), t_break);
    const double t_target = std::min(t_final, t_event);
    const double t_stop = std::min(t_final, t_discrete);
    while (context_->get_time() < t_target) {
      const double t_before = context_->get_time();
      previous_state_ = context_->get_continuous_state();  // same size each step: no allocation
      integrator_->Step(t_target, t_stop);
      CheckStateAdvanced(t_before);
      if (integrator_->stopped_at_crossing()) {
        ApplyWitnessEvents(integrator_->crossed_guards());
        RestartIntegrator();
      }
      CheckAndMonitor();
    }
    if (t_event <= t_target) {
      // At a breakpoint the integrator restarts (LeafSystem::DeclareBreakpoint).
      if (FireEventsDueAt(t_target) || t_break <= t_target) RestartIntegrator();
      // A publish (a log sample) changes nothing: the context was checked after the step.
      if (context_->change_count() != checked_change_count_) CheckAndMonitor();
    }
  }
  last_change_count_ = context_->change_count();
}

}  // namespace slung
