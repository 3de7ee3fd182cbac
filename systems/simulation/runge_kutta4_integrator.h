#pragma once

#include "systems/simulation/integrator.h"

namespace slung {

/// Classical fixed-step fourth-order Runge–Kutta. A step that would pass the target is
/// shortened to land on it, so outputs and events fall on exact times.
///
/// Witness guards are evaluated at both ends of each step; a step that crosses one is
/// bisected (repeating the RK4 step from its start with a shorter length) until the crossing is
/// bracketed to ~1e-13 s, and ends there. The step after the event completes the interrupted
/// step, so events do not shift the step grid (and logging samples on it stay where they were).
class RungeKutta4Integrator final : public Integrator {
 public:
  RungeKutta4Integrator(const System& system, Context* context, double step_size);
  std::string description() const override;
  double step_size() const { return h_; }

 private:
  void DoReset() override;
  double DoStep(double t_target, double t_stop) override;
  void DoSetWitnessGuards() override;
  // One RK4 step of length h from (t0, x0_) into xtmp_; false if the right-hand side failed.
  bool RungeKuttaStep(double t0, double h);
  // Whether any guard crosses between g0_ and `g`; marks the crossed ones if `mark`.
  bool AnyCrossing(const Eigen::VectorXd& g, bool mark);
  // Bisects the crossing inside a step of length h from (t0, x0_); leaves the state in xtmp_
  // and returns the step length that ends at the crossing.
  double LocateCrossing(double t0, double h);
  // Replaces guards that are exactly zero at the step start by their value a little later.
  void ActivateZeroGuards(double t0, double h);

  double h_;
  double resume_time_ = 0.0;  // end of a step interrupted by a crossing (<= t: none)
  Eigen::VectorXd x0_, k1_, k2_, k3_, k4_, xtmp_;
  Eigen::VectorXd g0_, g1_, xprobe_;
};

}  // namespace slung
