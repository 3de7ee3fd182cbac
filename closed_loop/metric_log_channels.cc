#include "closed_loop/metric_log_channels.h"

#include "systems/plant/slung_load_state.h"

namespace slung {

const std::vector<std::string>& MetricLogChannels::ChannelLabels() {
  static const std::vector<std::string> labels = {"x",      "y",     "z",   "alpha", "beta",
                                                  "thrust", "m_hat", "x_d", "y_d",   "z_d"};
  return labels;
}

MetricLogChannels::MetricLogChannels() : LeafSystem("metric_log_channels") {
  DeclareVectorInputPort("state", SlungLoadState::kSize);
  DeclareVectorInputPort("swing", 4);
  DeclareVectorInputPort("thrust", 1);
  DeclareVectorInputPort("mass_estimate", 1);
  DeclareVectorInputPort("reference", 9);
  DeclareVectorOutputPort("channels", static_cast<int>(ChannelLabels().size()),
                          &MetricLogChannels::CalcChannels, DirectFeedthrough::kYes);
}

void MetricLogChannels::CalcChannels(const Context& context, Eigen::VectorXd* out) const {
  Eigen::VectorXd& y = *out;
  y.segment<3>(0) = get_input_port(0).Eval(context).segment<3>(SlungLoadState::kPosition);
  y.segment<2>(3) = get_input_port(1).Eval(context).head<2>();
  y[5] = get_input_port(2).Eval(context)[0];
  y[6] = get_input_port(3).Eval(context)[0];
  y.segment<3>(7) = get_input_port(4).Eval(context).head<3>();
}

}  // namespace slung
