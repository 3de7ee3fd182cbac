#pragma once

#include "systems/framework/leaf_system.h"

namespace slung {

/// Samples its input every `period` seconds (at t = k * period) and holds it. The held value is
/// discrete state, so the output is not direct feedthrough: a sampled controller in a loop
/// breaks the algebraic loop. Ports: input "u", output "y".
class ZeroOrderHold final : public LeafSystem {
 public:
  ZeroOrderHold(double period, const Eigen::VectorXd& initial_value, std::string name = "zoh");
  ZeroOrderHold(double period, int size, std::string name = "zoh")
      : ZeroOrderHold(period, Eigen::VectorXd::Zero(size), std::move(name)) {}
  double period() const { return period_; }

 private:
  void Sample(const Context& context, Eigen::VectorXd* next) const;
  void CalcOutput(const Context& context, Eigen::VectorXd* y) const;
  double period_;
};

}  // namespace slung
