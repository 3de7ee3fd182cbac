#pragma once

#include "systems/framework/leaf_system.h"

namespace slung {

/// y = u0 + u1 + ... Ports: inputs "u0".."u{n-1}" of equal size, output "sum" (direct
/// feedthrough).
class Adder final : public LeafSystem {
 public:
  Adder(int num_inputs, int size, std::string name = "adder");

 private:
  void CalcSum(const Context& context, Eigen::VectorXd* y) const;
};

}  // namespace slung
