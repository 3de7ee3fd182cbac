#include "systems/framework/system.h"

#include <stdexcept>

namespace slung {
namespace {

template <class Port>
std::string PortNames(const std::vector<std::unique_ptr<Port>>& ports) {
  std::string names;
  for (const auto& p : ports) names += (names.empty() ? "'" : ", '") + p->name() + "'";
  return names.empty() ? "none" : names;
}

}  // namespace

System::System(std::string name) : name_(std::move(name)) {}
System::~System() = default;

void System::set_name(std::string name) {
  if (owner_ != nullptr) {
    throw std::logic_error("set_name: '" + name_ + "' already belongs to a diagram");
  }
  name_ = std::move(name);
}

void System::ThrowNoInputPort(int index) const {
  throw std::out_of_range("'" + name_ + "' has no input port " + std::to_string(index) +
                          " (it has " + std::to_string(num_input_ports()) + ")");
}

void System::ThrowNoOutputPort(int index) const {
  throw std::out_of_range("'" + name_ + "' has no output port " + std::to_string(index) +
                          " (it has " + std::to_string(num_output_ports()) + ")");
}

const InputPort& System::GetInputPort(const std::string& name) const {
  for (const auto& p : inputs_) {
    if (p->name() == name) return *p;
  }
  throw std::out_of_range("'" + name_ + "' has no input port '" + name +
                          "'; its inputs are: " + PortNames(inputs_));
}

const OutputPort& System::GetOutputPort(const std::string& name) const {
  for (const auto& p : outputs_) {
    if (p->name() == name) return *p;
  }
  throw std::out_of_range("'" + name_ + "' has no output port '" + name +
                          "'; its outputs are: " + PortNames(outputs_));
}

const InputPort& System::get_input_port() const {
  if (num_input_ports() != 1) {
    throw std::logic_error("'" + name_ + "' has " + std::to_string(num_input_ports()) +
                           " input ports, not exactly one");
  }
  return *inputs_[0];
}

const OutputPort& System::get_output_port() const {
  if (num_output_ports() != 1) {
    throw std::logic_error("'" + name_ + "' has " + std::to_string(num_output_ports()) +
                           " output ports, not exactly one");
  }
  return *outputs_[0];
}

const InputPort& System::AddInputPort(std::string name, int size) {
  if (size < 0) throw std::invalid_argument("'" + name_ + "': negative size for input " + name);
  for (const auto& p : inputs_) {
    if (p->name() == name) {
      throw std::logic_error("'" + name_ + "' declares input port '" + name + "' twice");
    }
  }
  inputs_.push_back(std::make_unique<InputPort>(this, num_input_ports(), std::move(name), size));
  return *inputs_.back();
}

const OutputPort& System::AddOutputPort(std::string name, int size,
                                        DirectFeedthrough direct_feedthrough) {
  if (size < 0) throw std::invalid_argument("'" + name_ + "': negative size for output " + name);
  for (const auto& p : outputs_) {
    if (p->name() == name) {
      throw std::logic_error("'" + name_ + "' declares output port '" + name + "' twice");
    }
  }
  outputs_.push_back(std::make_unique<OutputPort>(this, num_output_ports(), std::move(name), size,
                                                  direct_feedthrough));
  return *outputs_.back();
}

std::unique_ptr<Context> System::CreateDefaultContext() const {
  auto context = DoCreateContext(nullptr, nullptr, -1, nullptr);
  return context;
}

std::unique_ptr<Context> System::MakeContext(Context* root, Context* parent, int index,
                                             double* xc_storage) const {
  std::unique_ptr<Context> c(
      new Context(this, root, parent, index, xc_storage, num_continuous_states_));
  c->fixed_inputs_.resize(inputs_.size());
  c->has_fixed_input_.assign(inputs_.size(), 0);
  c->input_sources_.resize(inputs_.size());
  c->output_cache_.resize(outputs_.size());
  for (size_t i = 0; i < outputs_.size(); ++i) {
    c->output_cache_[i] = Eigen::VectorXd::Zero(outputs_[i]->size());
  }
  c->output_epoch_.assign(outputs_.size(), -1);
  return c;
}

void System::ValidateContext(const Context& context) const {
  if (context.system_ != this) {
    throw std::logic_error("context of '" + context.system_->name() + "' used with '" + name_ +
                           "'");
  }
}

void System::CalcTimeDerivatives(const Context& context,
                                 Eigen::Ref<Eigen::VectorXd> derivatives) const {
  if (context.system_ != this) ValidateContext(context);
  if (derivatives.size() != num_continuous_states_) {
    throw std::invalid_argument(
        "CalcTimeDerivatives: '" + name_ + "' has " + std::to_string(num_continuous_states_) +
        " continuous states, derivative vector has " + std::to_string(derivatives.size()));
  }
  DoCalcTimeDerivatives(context, derivatives);
}

std::string System::CheckInvariants(const Context& context) const {
  ValidateContext(context);
  return DoCheckInvariants(context);
}

void System::CollectPeriodicEvents(Context* context, std::vector<PeriodicEvent>* events) const {
  ValidateContext(*context);
  DoCollectPeriodicEvents(context, events);
}

void System::CollectWitnessFunctions(Context* context, std::vector<BoundWitness>* witnesses) const {
  ValidateContext(*context);
  DoCollectWitnessFunctions(context, witnesses);
}

const Eigen::VectorXd& System::DoEvalChildInput(const Context&, int, int) const {
  throw std::logic_error("'" + name_ + "' has no subsystems");
}

}  // namespace slung
