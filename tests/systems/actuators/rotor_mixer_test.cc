#include "systems/actuators/rotor_mixer.h"

#include <gtest/gtest.h>

#include "systems/simulation/simulator.h"

namespace slung {
namespace {

class RotorMixerTest : public ::testing::TestWithParam<RotorConfiguration::Frame> {};

TEST_P(RotorMixerTest, InvertsExactlyInsideTheLimits) {
  RotorConfiguration config;
  config.frame = GetParam();
  RotorMixer mixer(config);
  auto context = mixer.CreateDefaultContext();
  // Near hover of a 2 kg vehicle with modest torques: no rotor leaves [0, 6] N.
  const Eigen::Vector3d torque(0.05, -0.03, 0.01);
  mixer.get_input_port(0).FixValue(context.get(), 19.6);
  mixer.get_input_port(1).FixValue(context.get(), torque);
  EXPECT_NEAR(mixer.GetOutputPort("thrust").Eval(*context)[0], 19.6, 1e-12);
  EXPECT_LT((mixer.GetOutputPort("torque").Eval(*context) - torque).norm(), 1e-12);
  EXPECT_EQ(mixer.GetOutputPort("saturated").Eval(*context)[0], 0.0);
  const Eigen::VectorXd rotors = mixer.GetOutputPort("rotor_thrusts").Eval(*context);
  EXPECT_NEAR(rotors.sum(), 19.6, 1e-12);
  // Independent check of the geometry: the rotor forces' moments about the centre.
  EXPECT_NEAR((mixer.mixing_matrix() * rotors)[1], torque[0], 1e-12);
}

TEST_P(RotorMixerTest, SaturatesEachRotorAndSaysSo) {
  RotorConfiguration config;
  config.frame = GetParam();
  config.max_thrust = 4.0;
  RotorMixer mixer(config);
  auto context = mixer.CreateDefaultContext();
  mixer.get_input_port(0).FixValue(context.get(), 30.0);  // above 4 × 4 N
  mixer.get_input_port(1).FixValue(context.get(), Eigen::Vector3d::Zero());
  EXPECT_DOUBLE_EQ(mixer.GetOutputPort("thrust").Eval(*context)[0], 16.0);
  EXPECT_EQ(mixer.GetOutputPort("saturated").Eval(*context)[0], 1.0);
  // A torque demand beyond what differential thrust can give at zero collective: rotors
  // cannot pull negative, so the produced torque is smaller than commanded.
  mixer.get_input_port(0).FixValue(context.get(), 0.0);
  mixer.get_input_port(1).FixValue(context.get(), Eigen::Vector3d(0.2, 0, 0));
  const Eigen::VectorXd rotors = mixer.GetOutputPort("rotor_thrusts").Eval(*context);
  EXPECT_GE(rotors.minCoeff(), 0.0);
  EXPECT_LE(rotors.maxCoeff(), 4.0);
  EXPECT_EQ(mixer.GetOutputPort("saturated").Eval(*context)[0], 1.0);
}

INSTANTIATE_TEST_SUITE_P(Frames, RotorMixerTest,
                         ::testing::Values(RotorConfiguration::Frame::kX,
                                           RotorConfiguration::Frame::kPlus));

TEST(RotorMixerLagTest, FirstOrderResponse) {
  RotorConfiguration config;
  config.time_constant = 0.05;
  RotorMixer mixer(config);
  EXPECT_FALSE(mixer.GetOutputPort("thrust").direct_feedthrough());
  SimulatorConfig sc;
  sc.relative_tolerance = 1e-10;
  sc.absolute_tolerance = 1e-12;
  Simulator sim(mixer, nullptr, sc);
  mixer.get_input_port(0).FixValue(&sim.get_mutable_context(), 10.0);
  mixer.get_input_port(1).FixValue(&sim.get_mutable_context(), Eigen::Vector3d::Zero());
  sim.AdvanceTo(0.05);
  EXPECT_NEAR(mixer.GetOutputPort("thrust").Eval(sim.get_context())[0],
              10.0 * (1.0 - std::exp(-1.0)), 1e-7);
}

TEST(RotorMixerLagTest, RejectsBadConfiguration) {
  RotorConfiguration config;
  config.max_thrust = -1.0;
  EXPECT_THROW(RotorMixer{config}, std::invalid_argument);
}

}  // namespace
}  // namespace slung
