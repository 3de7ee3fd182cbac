#include "closed_loop/flight_log_channels.h"

#include "systems/plant/slung_load_dynamics.h"
#include "systems/plant/slung_load_state.h"

namespace slung {

const std::vector<std::string>& FlightLogChannels::ChannelLabels(bool disturbance_estimate) {
  // clang-format off
  static const std::vector<std::string> labels = {
      "x", "y", "z", "vx", "vy", "vz", "alpha", "beta", "alpha_dot", "beta_dot",
      "qw", "qx", "qy", "qz", "wx", "wy", "wz", "thrust", "tau_x", "tau_y", "tau_z",
      "fe_x", "fe_y", "fe_z", "xl", "yl", "zl", "tension", "m_hat",
      "x_d", "y_d", "z_d", "vx_d", "vy_d", "vz_d", "vxl", "vyl", "vzl",
      "thrust_produced", "rotor_saturated", "wind_x", "wind_y", "wind_z",
      "alpha_seen", "beta_seen", "alpha_dot_seen", "beta_dot_seen", "mode"};
  // clang-format on
  static const std::vector<std::string> with_estimate = [] {
    std::vector<std::string> all = labels;
    all.insert(all.end(), {"d_hat_x", "d_hat_y", "d_hat_z"});
    return all;
  }();
  return disturbance_estimate ? with_estimate : labels;
}

FlightLogChannels::FlightLogChannels(bool disturbance_estimate)
    : LeafSystem("flight_log_channels") {
  DeclareVectorInputPort("state", SlungLoadState::kSize);
  DeclareVectorInputPort("swing", 4);
  DeclareVectorInputPort("payload", 6);
  DeclareVectorInputPort("tension", 1);
  DeclareVectorInputPort("thrust", 1);
  DeclareVectorInputPort("torque", 3);
  DeclareVectorInputPort("force_quadrotor", 3);
  DeclareVectorInputPort("mass_estimate", 1);
  DeclareVectorInputPort("reference", 9);
  DeclareVectorInputPort("thrust_produced", 1);
  DeclareVectorInputPort("rotor_saturated", 1);
  DeclareVectorInputPort("wind", 3);
  DeclareVectorInputPort("measured_state", SlungLoadState::kSize);
  DeclareVectorInputPort("mode", 1);
  if (disturbance_estimate) {
    disturbance_port_ = DeclareVectorInputPort("disturbance_estimate", 3).index();
  }
  DeclareVectorOutputPort("channels", static_cast<int>(ChannelLabels(disturbance_estimate).size()),
                          &FlightLogChannels::CalcChannels, DirectFeedthrough::kYes);
}

void FlightLogChannels::CalcChannels(const Context& context, Eigen::VectorXd* out) const {
  using S = SlungLoadState;
  const Eigen::VectorXd& x = get_input_port(0).Eval(context);
  const Eigen::VectorXd& payload = get_input_port(2).Eval(context);
  const Eigen::VectorXd& reference = get_input_port(8).Eval(context);
  Eigen::VectorXd& y = *out;
  y.segment<3>(0) = x.segment<3>(S::kPosition);
  y.segment<3>(3) = x.segment<3>(S::kVelocity);
  y.segment<4>(6) = get_input_port(1).Eval(context);
  y.segment<4>(10) = x.segment<4>(S::kQuaternion);
  y.segment<3>(14) = x.segment<3>(S::kAngularVelocity);
  y[17] = get_input_port(4).Eval(context)[0];
  y.segment<3>(18) = get_input_port(5).Eval(context);
  y.segment<3>(21) = get_input_port(6).Eval(context);
  y.segment<3>(24) = payload.head<3>();
  y[27] = get_input_port(3).Eval(context)[0];
  y[28] = get_input_port(7).Eval(context)[0];
  y.segment<3>(29) = reference.head<3>();
  y.segment<3>(32) = reference.segment<3>(3);
  y.segment<3>(35) = payload.tail<3>();
  y[38] = get_input_port(9).Eval(context)[0];
  y[39] = get_input_port(10).Eval(context)[0];
  y.segment<3>(40) = get_input_port(11).Eval(context);
  // The swing the controllers see, from the cable direction of what they are given.
  const Eigen::VectorXd& seen = get_input_port(12).Eval(context);
  y.segment<4>(43) = SlungLoadDynamics::SwingFromCable(seen.segment<3>(S::kCableDirection),
                                                       seen.segment<3>(S::kCableRate));
  y[47] = get_input_port(13).Eval(context)[0];
  if (disturbance_port_ >= 0) y.segment<3>(48) = get_input_port(disturbance_port_).Eval(context);
}

}  // namespace slung
