#pragma once

#include "systems/framework/leaf_system.h"

namespace slung {

/// y = K u with a constant matrix K (or scalar k: y = k u). Ports: input "u", output "y"
/// (direct feedthrough).
class Gain final : public LeafSystem {
 public:
  Gain(const Eigen::MatrixXd& k, std::string name = "gain");
  Gain(double k, int size, std::string name = "gain");
  const Eigen::MatrixXd& matrix() const { return k_; }

 private:
  void CalcOutput(const Context& context, Eigen::VectorXd* y) const;
  Eigen::MatrixXd k_;
};

}  // namespace slung
