#include "systems/framework/ports.h"

#include <stdexcept>

#include "systems/framework/context.h"
#include "systems/framework/leaf_system.h"
#include "systems/framework/system.h"

namespace slung {

const Eigen::VectorXd& InputPort::Eval(const Context& context) const {
  if (context.system_ != system_) system_->ValidateContext(context);
  if (context.has_fixed_input_[index_]) return context.fixed_inputs_[index_];
  const Context::InputSource& source = context.input_sources_[index_];
  if (source.system != nullptr)
    return source.system->EvalOutputUnchecked(*source.context, source.port);
  if (context.parent_ == nullptr) {
    throw std::logic_error("Eval: input '" + name_ + "' of '" + system_->name() +
                           "' is neither connected nor fixed");
  }
  return context.parent_->system_->DoEvalChildInput(*context.parent_, context.index_in_parent_,
                                                    index_);
}

void InputPort::FixValue(Context* context, const Eigen::Ref<const Eigen::VectorXd>& value) const {
  system_->ValidateContext(*context);
  if (value.size() != size_) {
    throw std::invalid_argument("FixValue: input '" + name_ + "' of '" + system_->name() +
                                "' has size " + std::to_string(size_) + ", got " +
                                std::to_string(value.size()));
  }
  context->fixed_inputs_[index_] = value;
  context->has_fixed_input_[index_] = 1;
  context->Invalidate();
}

const Eigen::VectorXd& OutputPort::Eval(const Context& context) const {
  if (context.system_ != system_) system_->ValidateContext(context);
  return system_->DoEvalOutput(context, index_);
}

}  // namespace slung
