// Every trajectory.csv column carries the signal its name and docs/outputs.md promise. The
// expected source of each column is written out here by name, independently of the block's
// own index arithmetic, and every input element gets a distinct value so a swapped, shifted or
// duplicated column shows.
#include "closed_loop/flight_log_channels.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "systems/plant/slung_load_dynamics.h"
#include "systems/plant/slung_load_state.h"

namespace slung {
namespace {

using S = SlungLoadState;

// Input port name and element of every column, from the column names' meaning.
std::map<std::string, std::pair<std::string, int>> ExpectedSources() {
  std::map<std::string, std::pair<std::string, int>> m;
  const char* xyz[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    const std::string a = xyz[i];
    m[a] = {"state", S::kPosition + i};
    m["v" + a] = {"state", S::kVelocity + i};
    m["w" + a] = {"state", S::kAngularVelocity + i};
    m["tau_" + a] = {"torque", i};
    m["fe_" + a] = {"force_quadrotor", i};
    m[a + "l"] = {"payload", i};
    m["v" + a + "l"] = {"payload", 3 + i};
    m[a + "_d"] = {"reference", i};
    m["v" + a + "_d"] = {"reference", 3 + i};
    m["wind_" + a] = {"wind", i};
    m["d_hat_" + a] = {"disturbance_estimate", i};
  }
  const char* q[4] = {"qw", "qx", "qy", "qz"};
  for (int i = 0; i < 4; ++i) m[q[i]] = {"state", S::kQuaternion + i};
  const char* swing[4] = {"alpha", "beta", "alpha_dot", "beta_dot"};
  for (int i = 0; i < 4; ++i) m[swing[i]] = {"swing", i};
  m["thrust"] = {"thrust", 0};
  m["tension"] = {"tension", 0};
  m["m_hat"] = {"mass_estimate", 0};
  m["thrust_produced"] = {"thrust_produced", 0};
  m["rotor_saturated"] = {"rotor_saturated", 0};
  m["mode"] = {"mode", 0};
  return m;
}

TEST(FlightLogChannelsTest, EveryColumnIsItsNamedSource) {
  for (bool with_estimate : {false, true}) {
    const FlightLogChannels block(with_estimate);
    auto context = block.CreateDefaultContext();
    // Distinct values: input k, element j -> 100 k + j + 0.25.
    std::map<std::string, Eigen::VectorXd> inputs;
    for (int k = 0; k < block.num_input_ports(); ++k) {
      const InputPort& port = block.get_input_port(k);
      Eigen::VectorXd v(port.size());
      for (int j = 0; j < port.size(); ++j) v[j] = 100.0 * k + j + 0.25;
      inputs[port.name()] = v;
    }
    // What the controllers are given holds a real cable state, so that its swing is defined.
    const SlungLoadDynamics::SwingVector seen(0.3, -0.2, 0.7, -1.1);
    Eigen::Vector3d n, n_dot;
    SlungLoadDynamics::CableFromSwing(seen, &n, &n_dot);
    inputs["measured_state"].segment<3>(S::kCableDirection) = n;
    inputs["measured_state"].segment<3>(S::kCableRate) = n_dot;
    for (int k = 0; k < block.num_input_ports(); ++k) {
      const InputPort& port = block.get_input_port(k);
      port.FixValue(context.get(), inputs[port.name()]);
    }

    const Eigen::VectorXd y = block.get_output_port(0).Eval(*context);
    const std::vector<std::string>& labels = FlightLogChannels::ChannelLabels(with_estimate);
    ASSERT_EQ(y.size(), static_cast<int>(labels.size()));
    const auto sources = ExpectedSources();
    const std::map<std::string, double> seen_columns = {{"alpha_seen", seen[0]},
                                                        {"beta_seen", seen[1]},
                                                        {"alpha_dot_seen", seen[2]},
                                                        {"beta_dot_seen", seen[3]}};
    for (int c = 0; c < y.size(); ++c) {
      const std::string& label = labels[c];
      if (auto s = seen_columns.find(label); s != seen_columns.end()) {
        EXPECT_NEAR(y[c], s->second, 1e-12) << label;
        continue;
      }
      auto source = sources.find(label);
      ASSERT_NE(source, sources.end()) << "no expected source for column " << label;
      EXPECT_EQ(y[c], inputs.at(source->second.first)[source->second.second])
          << label << " should be " << source->second.first << "[" << source->second.second
          << "]";
    }
  }
}

}  // namespace
}  // namespace slung
