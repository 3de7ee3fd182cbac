#include "systems/primitives/gain.h"

namespace slung {

Gain::Gain(const Eigen::MatrixXd& k, std::string name) : LeafSystem(std::move(name)), k_(k) {
  DeclareVectorInputPort("u", static_cast<int>(k.cols()));
  DeclareVectorOutputPort("y", static_cast<int>(k.rows()), &Gain::CalcOutput,
                          DirectFeedthrough::kYes);
}

Gain::Gain(double k, int size, std::string name)
    : Gain(Eigen::MatrixXd::Identity(size, size) * k, std::move(name)) {}

void Gain::CalcOutput(const Context& context, Eigen::VectorXd* y) const {
  y->noalias() = k_ * get_input_port(0).Eval(context);
}

}  // namespace slung
