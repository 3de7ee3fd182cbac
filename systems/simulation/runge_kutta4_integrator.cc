#include "systems/simulation/runge_kutta4_integrator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "common/string_format.h"
#include "systems/simulation/simulation_error.h"

namespace slung {

RungeKutta4Integrator::RungeKutta4Integrator(const System& system, Context* context,
                                             double step_size)
    : Integrator(system, context), h_(step_size) {
  if (!(step_size > 0.0))
    throw std::invalid_argument("RungeKutta4Integrator: step size must be > 0");
  const int n = system.num_continuous_states();
  x0_.resize(n);
  k1_.resize(n);
  k2_.resize(n);
  k3_.resize(n);
  k4_.resize(n);
  xtmp_.resize(n);
}

std::string RungeKutta4Integrator::description() const {
  return StrFormat("RK4, fixed step %g s", h_);
}

void RungeKutta4Integrator::DoReset() {}

void RungeKutta4Integrator::DoSetWitnessGuards() {
  g0_.resize(num_guards());
  g1_.resize(num_guards());
  xprobe_.resize(system().num_continuous_states());
}

bool RungeKutta4Integrator::RungeKuttaStep(double t0, double h) {
  bool ok = EvalDerivatives(t0, x0_.data(), k1_.data());
  xtmp_ = x0_ + 0.5 * h * k1_;
  ok = ok && EvalDerivatives(t0 + 0.5 * h, xtmp_.data(), k2_.data());
  xtmp_ = x0_ + 0.5 * h * k2_;
  ok = ok && EvalDerivatives(t0 + 0.5 * h, xtmp_.data(), k3_.data());
  xtmp_ = x0_ + h * k3_;
  ok = ok && EvalDerivatives(t0 + h, xtmp_.data(), k4_.data());
  if (ok) xtmp_ = x0_ + (h / 6.0) * (k1_ + 2.0 * k2_ + 2.0 * k3_ + k4_);
  return ok;
}

bool RungeKutta4Integrator::AnyCrossing(const Eigen::VectorXd& g, bool mark) {
  bool any = false;
  std::vector<char>& crossed = mutable_crossed();
  for (int i = 0; i < num_guards(); ++i) {
    const bool c = IsWitnessCrossing(guard_directions()[i], g0_[i], g[i]);
    any = any || c;
    if (mark) crossed[i] = c;
  }
  return any;
}

double RungeKutta4Integrator::LocateCrossing(double t0, double h) {
  // Invariant: no crossing over [t0, t0 + lo], a crossing over [t0, t0 + hi].
  double lo = 0.0, hi = h;
  const double tolerance = 1e-13 * std::max(1.0, std::abs(t0) + h);
  for (int iteration = 0; iteration < 200 && hi - lo > tolerance; ++iteration) {
    const double mid = 0.5 * (lo + hi);
    if (!RungeKuttaStep(t0, mid) || !EvalGuards(t0 + mid, xtmp_.data(), g1_.data())) {
      RethrowPendingFailure(t0 + mid);
    }
    (AnyCrossing(g1_, false) ? hi : lo) = mid;
  }
  if (!RungeKuttaStep(t0, hi) || !EvalGuards(t0 + hi, xtmp_.data(), g1_.data())) {
    RethrowPendingFailure(t0 + hi);
  }
  AnyCrossing(g1_, true);
  return hi;
}

void RungeKutta4Integrator::ActivateZeroGuards(double t0, double h) {
  bool any_zero = false;
  for (int i = 0; i < num_guards(); ++i) any_zero = any_zero || g0_[i] == 0.0;
  if (!any_zero) return;
  // As CVODE does: a guard exactly zero at the start (an event's handler put the state on the
  // switching surface) takes its sign from a short linear probe, so that it can cross again.
  const double delta = 1e-3 * h;
  xprobe_ = x0_ + delta * k1_;
  if (!EvalGuards(t0 + delta, xprobe_.data(), g1_.data())) RethrowPendingFailure(t0 + delta);
  for (int i = 0; i < num_guards(); ++i) {
    if (g0_[i] == 0.0) g0_[i] = g1_[i];
  }
}

double RungeKutta4Integrator::DoStep(double t_target, double) {
  Context& c = context();
  const double t0 = c.get_time();
  double h = std::min(h_, t_target - t0);
  // After a crossing inside a step, finish that step so the grid does not move.
  if (resume_time_ > t0) h = std::min(resume_time_ - t0, t_target - t0);
  // Avoid a sliver step from round-off: land on the target if within 1e-9 of a step.
  if (t_target - t0 - h < 1e-9 * h_) h = t_target - t0;
  x0_ = c.get_continuous_state();
  if (num_guards() > 0 && !EvalGuards(t0, x0_.data(), g0_.data())) RethrowPendingFailure(t0);
  if (!RungeKuttaStep(t0, h)) RethrowPendingFailure(t0);
  if (num_guards() > 0) ActivateZeroGuards(t0, h);
  double t1 = (h == t_target - t0) ? t_target : t0 + h;
  if (num_guards() > 0) {
    if (!EvalGuards(t1, xtmp_.data(), g1_.data())) RethrowPendingFailure(t1);
    if (AnyCrossing(g1_, false)) {
      resume_time_ = t1;
      const double h_cross = LocateCrossing(t0, h);
      t1 = t0 + h_cross;
      if (t1 >= resume_time_) resume_time_ = 0.0;
      SetCrossing(true);
    }
  }
  c.SetTimeAndContinuousState(t1, xtmp_.data());
  ++mutable_statistics().steps;
  return t1;
}

}  // namespace slung
