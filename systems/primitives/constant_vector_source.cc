#include "systems/primitives/constant_vector_source.h"

#include <stdexcept>

namespace slung {

ConstantVectorSource::ConstantVectorSource(const Eigen::VectorXd& value, std::string name)
    : LeafSystem(std::move(name)) {
  DeclareNumericParameters(value);
  DeclareVectorOutputPort("y", static_cast<int>(value.size()), &ConstantVectorSource::CalcOutput,
                          DirectFeedthrough::kNo);
}

void ConstantVectorSource::SetValue(Context* context,
                                    const Eigen::Ref<const Eigen::VectorXd>& value) const {
  ValidateContext(*context);
  if (value.size() != num_numeric_parameters()) {
    throw std::invalid_argument("'" + name() + "': SetValue of size " +
                                std::to_string(value.size()) + ", expected " +
                                std::to_string(num_numeric_parameters()));
  }
  context->get_mutable_numeric_parameters() = value;
}

void ConstantVectorSource::CalcOutput(const Context& context, Eigen::VectorXd* y) const {
  *y = context.get_numeric_parameters();
}

}  // namespace slung
