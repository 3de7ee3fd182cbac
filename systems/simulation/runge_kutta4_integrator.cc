#include "systems/simulation/runge_kutta4_integrator.h"

#include <algorithm>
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

double RungeKutta4Integrator::DoStep(double t_target, double) {
  Context& c = context();
  const double t0 = c.get_time();
  double h = std::min(h_, t_target - t0);
  // Avoid a sliver step from round-off: land on the target if within 1e-9 of a step.
  if (t_target - t0 - h < 1e-9 * h_) h = t_target - t0;
  x0_ = c.get_continuous_state();
  bool ok = EvalDerivatives(t0, x0_.data(), k1_.data());
  xtmp_ = x0_ + 0.5 * h * k1_;
  ok = ok && EvalDerivatives(t0 + 0.5 * h, xtmp_.data(), k2_.data());
  xtmp_ = x0_ + 0.5 * h * k2_;
  ok = ok && EvalDerivatives(t0 + 0.5 * h, xtmp_.data(), k3_.data());
  xtmp_ = x0_ + h * k3_;
  ok = ok && EvalDerivatives(t0 + h, xtmp_.data(), k4_.data());
  if (!ok) RethrowPendingFailure(t0);
  xtmp_ = x0_ + (h / 6.0) * (k1_ + 2.0 * k2_ + 2.0 * k3_ + k4_);
  const double t1 = (h == t_target - t0) ? t_target : t0 + h;
  c.SetTimeAndContinuousState(t1, xtmp_.data());
  ++mutable_statistics().steps;
  return t1;
}

}  // namespace slung
