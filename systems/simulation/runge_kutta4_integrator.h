#pragma once

#include "systems/simulation/integrator.h"

namespace slung {

/// Classical fixed-step fourth-order Runge–Kutta. A step that would pass the target is
/// shortened to land on it, so outputs and events fall on exact times.
class RungeKutta4Integrator final : public Integrator {
 public:
  RungeKutta4Integrator(const System& system, Context* context, double step_size);
  std::string description() const override;
  double step_size() const { return h_; }

 private:
  void DoReset() override;
  double DoStep(double t_target, double t_stop) override;

  double h_;
  Eigen::VectorXd x0_, k1_, k2_, k3_, k4_, xtmp_;
};

}  // namespace slung
