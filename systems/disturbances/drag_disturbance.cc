#include "systems/disturbances/drag_disturbance.h"

#include <cmath>
#include <stdexcept>

#include "systems/plant/slung_load_state.h"

namespace slung {

DragDisturbance::DragDisturbance(const DragParameters& parameters, std::string name)
    : LeafSystem(std::move(name)), parameters_(parameters) {
  if (!(parameters_.linear >= 0.0) || !(parameters_.quadratic >= 0.0) ||
      !std::isfinite(parameters_.linear) || !std::isfinite(parameters_.quadratic)) {
    throw std::invalid_argument("DragDisturbance: μ1 and μ2 must be finite and >= 0");
  }
  if (parameters_.on_payload) {
    state_port_ = DeclareVectorInputPort("payload", 6).index();
    velocity_offset_ = 3;
  } else {
    state_port_ = DeclareVectorInputPort("state", SlungLoadState::kSize).index();
    velocity_offset_ = SlungLoadState::kVelocity;
  }
  if (parameters_.wind_input) wind_port_ = DeclareVectorInputPort("wind", 3).index();
  DeclareVectorOutputPort("force", 3, &DragDisturbance::CalcForce, DirectFeedthrough::kYes);
}

Eigen::Vector3d DragDisturbance::Force(const DragParameters& p, const Eigen::Vector3d& v) {
  return -(p.linear + p.quadratic * v.norm()) * v;
}

void DragDisturbance::CalcForce(const Context& context, Eigen::VectorXd* force) const {
  Eigen::Vector3d v = get_input_port(state_port_).Eval(context).segment<3>(velocity_offset_);
  if (wind_port_ >= 0) v -= get_input_port(wind_port_).Eval(context);
  *force = Force(parameters_, v);
}

}  // namespace slung
