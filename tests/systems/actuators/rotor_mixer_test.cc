#include "systems/actuators/rotor_mixer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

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
}

// The rotor thrusts for pure roll and pure yaw, derived by hand from the geometry (not from the
// mixer's matrix): the force balance sum t_i = f with the moment r_i x (t_i e_z) about the
// centre, and the reaction torque s_i c t_i of each rotor.
Eigen::Vector4d Thrusts(const RotorMixer& mixer, double f, const Eigen::Vector3d& torque) {
  auto context = mixer.CreateDefaultContext();
  mixer.get_input_port(0).FixValue(context.get(), f);
  mixer.get_input_port(1).FixValue(context.get(), torque);
  return mixer.GetOutputPort("rotor_thrusts").Eval(*context);
}

TEST_P(RotorMixerTest, GeometryMatchesAHandDerivation) {
  RotorConfiguration config;
  config.frame = GetParam();
  config.arm_length = 0.25;
  config.yaw_coefficient = 0.02;
  const RotorMixer mixer(config);
  const double f = 12.0, l = config.arm_length, c = config.yaw_coefficient;
  const Eigen::Vector4d hover = Thrusts(mixer, f, Eigen::Vector3d::Zero());
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(hover[i], f / 4, 1e-12);
  // Pure yaw: t_i = f/4 + s_i tau_z/(4c); the two raised rotors sit opposite each other.
  const double tz = 0.04;
  const Eigen::Vector4d yaw = Thrusts(mixer, f, Eigen::Vector3d(0, 0, tz));
  std::vector<int> raised;
  for (int i = 0; i < 4; ++i) {
    const double d = yaw[i] - f / 4;
    EXPECT_NEAR(std::abs(d), tz / (4 * c), 1e-12) << i;
    if (d > 0) raised.push_back(i);
  }
  ASSERT_EQ(raised.size(), 2u);
  EXPECT_EQ(raised[1] - raised[0], 2) << "same-spin rotors are diagonal";
  // Pure roll: moment y_i t_i. X frame: every rotor at |y| = l/sqrt(2), t_i = f/4 ± tx/(4 l/√2);
  // plus frame: two rotors at |y| = l take ±tx/(2l), the two on the x axis stay at f/4.
  const double tx = 0.06;
  const Eigen::Vector4d roll = Thrusts(mixer, f, Eigen::Vector3d(tx, 0, 0));
  std::vector<double> change;
  for (int i = 0; i < 4; ++i) change.push_back(roll[i] - f / 4);
  std::sort(change.begin(), change.end());
  const double a = l / std::sqrt(2.0);
  const std::vector<double> expected =
      GetParam() == RotorConfiguration::Frame::kX
          ? std::vector<double>{-tx / (4 * a), -tx / (4 * a), tx / (4 * a), tx / (4 * a)}
          : std::vector<double>{-tx / (2 * l), 0.0, 0.0, tx / (2 * l)};
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(change[i], expected[i], 1e-12) << i;
  // Pitch is roll turned by 90 degrees: the same magnitudes.
  const Eigen::Vector4d pitch = Thrusts(mixer, f, Eigen::Vector3d(0, tx, 0));
  std::vector<double> pitch_change;
  for (int i = 0; i < 4; ++i) pitch_change.push_back(pitch[i] - f / 4);
  std::sort(pitch_change.begin(), pitch_change.end());
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(pitch_change[i], expected[i], 1e-12) << i;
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
  const Eigen::VectorXd produced = mixer.GetOutputPort("torque").Eval(*context);
  EXPECT_GT(produced[0], 0.0);  // the commanded direction
  EXPECT_LT(produced[0], 0.2);  // but less of it
  EXPECT_NEAR(produced[0], 0.2 / 2, 1e-12) << "negative halves of the commands clipped to 0";
}

TEST_P(RotorMixerTest, MinimumThrustIsAFloorPerRotor) {
  RotorConfiguration config;
  config.frame = GetParam();
  config.min_thrust = 1.0;
  config.initial_thrust = 1.0;  // must lie within the limits
  RotorMixer mixer(config);
  auto context = mixer.CreateDefaultContext();
  mixer.get_input_port(0).FixValue(context.get(), 2.0);  // below 4 x 1 N
  mixer.get_input_port(1).FixValue(context.get(), Eigen::Vector3d::Zero());
  EXPECT_DOUBLE_EQ(mixer.GetOutputPort("thrust").Eval(*context)[0], 4.0);
  EXPECT_EQ(mixer.GetOutputPort("saturated").Eval(*context)[0], 1.0);
  mixer.get_input_port(0).FixValue(context.get(), 10.0);
  EXPECT_DOUBLE_EQ(mixer.GetOutputPort("thrust").Eval(*context)[0], 10.0);
  EXPECT_EQ(mixer.GetOutputPort("saturated").Eval(*context)[0], 0.0);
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

// Flown with a floor: from min_thrust each rotor lags towards its share f/4 of the command,
// t_i(t) = f/4 - (f/4 - t_min) e^(-t/T).
TEST(RotorMixerLagTest, LagStartsFromTheMinimumThrust) {
  RotorConfiguration config;
  config.time_constant = 0.05;
  config.min_thrust = 1.0;
  config.initial_thrust = 1.0;
  RotorMixer mixer(config);
  SimulatorConfig sc;
  sc.relative_tolerance = 1e-10;
  sc.absolute_tolerance = 1e-12;
  Simulator sim(mixer, nullptr, sc);
  mixer.get_input_port(0).FixValue(&sim.get_mutable_context(), 0.0);  // clipped to the floor
  mixer.get_input_port(1).FixValue(&sim.get_mutable_context(), Eigen::Vector3d::Zero());
  sim.AdvanceTo(0.1);
  EXPECT_NEAR(mixer.GetOutputPort("thrust").Eval(sim.get_context())[0], 4.0, 1e-9);
  mixer.get_input_port(0).FixValue(&sim.get_mutable_context(), 10.0);
  sim.AdvanceTo(0.15);
  EXPECT_NEAR(mixer.GetOutputPort("thrust").Eval(sim.get_context())[0],
              4.0 * (2.5 - 1.5 * std::exp(-1.0)), 1e-6);
}

TEST(RotorMixerLagTest, RejectsBadConfiguration) {
  RotorConfiguration config;
  config.max_thrust = -1.0;
  EXPECT_THROW(RotorMixer{config}, std::invalid_argument);
}

}  // namespace
}  // namespace slung
