#include "systems/actuators/rotor_mixer.h"

#include <cmath>
#include <stdexcept>

namespace slung {

void RotorConfiguration::Validate() const {
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw std::invalid_argument(std::string("rotors: ") + name + " must be positive and finite");
    }
  };
  positive(arm_length, "arm_length");
  positive(yaw_coefficient, "yaw_coefficient");
  positive(max_thrust, "max_thrust");
  if (!(min_thrust >= 0.0) || !(min_thrust < max_thrust)) {
    throw std::invalid_argument("rotors: min_thrust must be in [0, max_thrust)");
  }
  if (!(time_constant >= 0.0) || !std::isfinite(time_constant)) {
    throw std::invalid_argument("rotors: time_constant must be >= 0 and finite");
  }
  if (!(initial_thrust >= min_thrust) || !(initial_thrust <= max_thrust)) {
    throw std::invalid_argument("rotors: initial_thrust must be in [min_thrust, max_thrust]");
  }
}

RotorMixer::RotorMixer(const RotorConfiguration& configuration, std::string name)
    : LeafSystem(std::move(name)),
      configuration_(configuration),
      lagged_(configuration.time_constant > 0.0) {
  configuration.Validate();
  const double l = configuration.arm_length;
  const double c = configuration.yaw_coefficient;
  // Rotor positions (front-right first, counter-clockwise seen from above) and spin signs.
  Eigen::Matrix<double, 2, 4> position;
  if (configuration.frame == RotorConfiguration::Frame::kX) {
    const double a = l / std::sqrt(2.0);
    position << a, -a, -a, a,  //
        -a, -a, a, a;
  } else {
    position << l, 0, -l, 0,  //
        0, -l, 0, l;
  }
  const Eigen::Vector4d spin(1, -1, 1, -1);
  for (int i = 0; i < 4; ++i) {
    mixing_.col(i) << 1.0, position(1, i), -position(0, i), spin[i] * c;
  }
  unmixing_ = mixing_.inverse();

  DeclareVectorInputPort("thrust", 1);
  DeclareVectorInputPort("torque", 3);
  if (lagged_) {
    DeclareContinuousState(Eigen::Vector4d::Constant(configuration_.initial_thrust));
  }
  DeclareVectorOutputPort("thrust", 1, &RotorMixer::CalcThrust,
                          lagged_ ? DirectFeedthrough::kNo : DirectFeedthrough::kYes);
  DeclareVectorOutputPort("torque", 3, &RotorMixer::CalcTorque,
                          lagged_ ? DirectFeedthrough::kNo : DirectFeedthrough::kYes);
  DeclareVectorOutputPort("rotor_thrusts", 4, &RotorMixer::CalcRotorThrusts,
                          lagged_ ? DirectFeedthrough::kNo : DirectFeedthrough::kYes);
  DeclareVectorOutputPort("saturated", 1, &RotorMixer::CalcSaturated, DirectFeedthrough::kYes);
}

Eigen::Vector4d RotorMixer::RotorCommands(double thrust, const Eigen::Vector3d& torque,
                                          bool* saturated) const {
  const Eigen::Vector4d wrench(thrust, torque[0], torque[1], torque[2]);
  const Eigen::Vector4d raw = unmixing_ * wrench;
  const Eigen::Vector4d clipped =
      raw.cwiseMax(configuration_.min_thrust).cwiseMin(configuration_.max_thrust);
  if (saturated != nullptr) *saturated = (clipped - raw).cwiseAbs().maxCoeff() > 0.0;
  return clipped;
}

Eigen::Vector4d RotorMixer::RotorThrusts(const Context& context) const {
  if (lagged_) return context.get_continuous_state().head<4>();
  return RotorCommands(get_input_port(0).Eval(context)[0],
                       get_input_port(1).Eval(context).head<3>(), nullptr);
}

void RotorMixer::DoCalcTimeDerivatives(const Context& context,
                                       Eigen::Ref<Eigen::VectorXd> derivatives) const {
  const Eigen::Vector4d command = RotorCommands(get_input_port(0).Eval(context)[0],
                                                get_input_port(1).Eval(context).head<3>(), nullptr);
  derivatives = (command - context.get_continuous_state().head<4>()) / configuration_.time_constant;
}

void RotorMixer::CalcThrust(const Context& context, Eigen::VectorXd* out) const {
  (*out)[0] = (mixing_ * RotorThrusts(context))[0];
}

void RotorMixer::CalcTorque(const Context& context, Eigen::VectorXd* out) const {
  *out = (mixing_ * RotorThrusts(context)).tail<3>();
}

void RotorMixer::CalcRotorThrusts(const Context& context, Eigen::VectorXd* out) const {
  *out = RotorThrusts(context);
}

void RotorMixer::CalcSaturated(const Context& context, Eigen::VectorXd* out) const {
  bool saturated = false;
  RotorCommands(get_input_port(0).Eval(context)[0], get_input_port(1).Eval(context).head<3>(),
                &saturated);
  (*out)[0] = saturated ? 1.0 : 0.0;
}

}  // namespace slung
