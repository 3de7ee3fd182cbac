#include "systems/primitives/zero_order_hold.h"

namespace slung {

ZeroOrderHold::ZeroOrderHold(double period, const Eigen::VectorXd& initial_value, std::string name)
    : LeafSystem(std::move(name)), period_(period) {
  const int n = static_cast<int>(initial_value.size());
  DeclareVectorInputPort("u", n);
  DeclareDiscreteState(initial_value);
  DeclareVectorOutputPort("y", n, &ZeroOrderHold::CalcOutput, DirectFeedthrough::kNo);
  DeclarePeriodicDiscreteUpdateEvent(period, 0.0, &ZeroOrderHold::Sample);
}

void ZeroOrderHold::Sample(const Context& context, Eigen::VectorXd* next) const {
  *next = get_input_port(0).Eval(context);
}

void ZeroOrderHold::CalcOutput(const Context& context, Eigen::VectorXd* y) const {
  *y = context.get_discrete_state();
}

}  // namespace slung
