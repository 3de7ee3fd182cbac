#include "systems/primitives/adder.h"

#include <stdexcept>

namespace slung {

Adder::Adder(int num_inputs, int size, std::string name) : LeafSystem(std::move(name)) {
  if (num_inputs < 1) throw std::invalid_argument("Adder needs at least one input");
  for (int i = 0; i < num_inputs; ++i) {
    std::string port = std::to_string(i);
    port.insert(0, 1, 'u');  // not "u" + ...: g++ 12 -O2 warns falsely (-Wrestrict) on that
    DeclareVectorInputPort(std::move(port), size);
  }
  DeclareVectorOutputPort("sum", size, &Adder::CalcSum, DirectFeedthrough::kYes);
}

void Adder::CalcSum(const Context& context, Eigen::VectorXd* y) const {
  *y = get_input_port(0).Eval(context);
  for (int i = 1; i < num_input_ports(); ++i) *y += get_input_port(i).Eval(context);
}

}  // namespace slung
