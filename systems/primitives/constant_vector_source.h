#pragma once

#include "systems/framework/leaf_system.h"

namespace slung {

/// Outputs a constant vector, stored as the context's numeric parameters so it can be changed
/// per context. Ports: output "y" (size of the value).
class ConstantVectorSource final : public LeafSystem {
 public:
  explicit ConstantVectorSource(const Eigen::VectorXd& value, std::string name = "constant");
  void SetValue(Context* context, const Eigen::Ref<const Eigen::VectorXd>& value) const;

 private:
  void CalcOutput(const Context& context, Eigen::VectorXd* y) const;
};

}  // namespace slung
