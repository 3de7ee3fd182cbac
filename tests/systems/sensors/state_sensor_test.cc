#include "systems/sensors/state_sensor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "systems/framework/diagram_builder.h"
#include "systems/math/counter_random.h"
#include "systems/math/so3.h"
#include "systems/plant/quadrotor_slung_load_plant.h"
#include "systems/plant/slung_load_dynamics.h"
#include "systems/plant/slung_load_state.h"
#include "systems/primitives/constant_vector_source.h"
#include "systems/simulation/simulator.h"
#include "tests/common/allocation_counter.h"

namespace slung {
namespace {

using Eigen::Vector3d;
using Eigen::Vector4d;
using Eigen::VectorXd;
using S = SlungLoadState;

bool Identical(const VectorXd& a, const VectorXd& b) {
  return a.size() == b.size() && (a.array() == b.array()).all();
}

// A state away from every special value: moving, tilted, swinging.
VectorXd TestState() {
  const Vector4d q = QuaternionExp(Vector3d(0.2, -0.1, 0.7));
  return SlungLoadDynamics::MakeState(Vector3d(1.0, -2.0, 3.0), Vector3d(0.5, 0.2, -0.3),
                                      SlungLoadDynamics::SwingVector(0.15, -0.25, 0.4, -0.6), q,
                                      Vector3d(0.1, -0.2, 0.3));
}

StateSensorParameters NoisyParameters(uint64_t seed) {
  StateSensorParameters p;
  p.sample_period = 0.01;
  p.position_std = 0.05;
  p.velocity_std = 0.1;
  p.attitude_std = 0.02;
  p.angular_velocity_std = 0.03;
  p.swing_angle_std = 0.01;
  p.swing_rate_std = 0.2;
  p.seed = seed;
  return p;
}

// Runs the sensor's discrete update `count` times on the fixed input `x`; returns the
// measurements, one column per sample.
Eigen::MatrixXd Samples(const StateSensor& sensor, const VectorXd& x, int count) {
  auto context = sensor.CreateDefaultContext();
  sensor.state_input().FixValue(context.get(), x);
  VectorXd next(sensor.num_discrete_states());
  Eigen::MatrixXd out(S::kSize, count);
  for (int k = 0; k < count; ++k) {
    sensor.CalcDiscreteUpdate(*context, 0, &next);
    context->get_mutable_discrete_state() = next;
    out.col(k) = sensor.measured_state_output().Eval(*context);
  }
  return out;
}

// The 16 noise components of a measurement y of x, in the documented channel order: position,
// velocity, body-frame attitude error (rotation vector), body rates, α, β, α̇, β̇.
Eigen::Matrix<double, 16, 1> Errors(const VectorXd& y, const VectorXd& x) {
  Eigen::Matrix<double, 16, 1> e;
  e.segment<3>(0) = y.segment<3>(S::kPosition) - x.segment<3>(S::kPosition);
  e.segment<3>(3) = y.segment<3>(S::kVelocity) - x.segment<3>(S::kVelocity);
  const Eigen::Matrix3d r = QuaternionToRotation(x.segment<4>(S::kQuaternion));
  const Eigen::Matrix3d r_measured = QuaternionToRotation(y.segment<4>(S::kQuaternion));
  e.segment<3>(6) = LogSO3(r.transpose() * r_measured);
  e.segment<3>(9) = y.segment<3>(S::kAngularVelocity) - x.segment<3>(S::kAngularVelocity);
  const Vector4d swing = SlungLoadDynamics::SwingFromCable(x.segment<3>(S::kCableDirection),
                                                           x.segment<3>(S::kCableRate));
  const Vector4d measured = SlungLoadDynamics::SwingFromCable(y.segment<3>(S::kCableDirection),
                                                              y.segment<3>(S::kCableRate));
  e.segment<4>(12) = measured - swing;
  return e;
}

TEST(StateSensorTest, WithoutNoiseItIsAnExactSampleAndHoldOfThePlant) {
  const double h = 0.05;
  DiagramBuilder builder;
  const SlungLoadParameters vehicle;
  // Thrust above hover, a side force and an initial swing: every entry of the state moves.
  const VectorXd x0 =
      QuadrotorSlungLoadPlant::MakeState(Vector3d(0.0, 0.0, 1.0), Vector3d(0.3, 0.0, 0.0),
                                         SlungLoadDynamics::SwingVector(0.2, -0.1, 0.5, 0.3),
                                         Vector4d(1, 0, 0, 0), Vector3d(0.0, 0.0, 0.4));
  auto* plant = builder.AddSystem<QuadrotorSlungLoadPlant>(vehicle, x0);
  const double hover = (vehicle.quadrotor_mass + vehicle.payload_mass) * vehicle.gravity;
  auto* thrust =
      builder.AddSystem<ConstantVectorSource>(VectorXd::Constant(1, 1.1 * hover), "thrust");
  auto* torque = builder.AddSystem<ConstantVectorSource>(Vector3d(1e-3, -2e-3, 0.0), "torque");
  auto* force = builder.AddSystem<ConstantVectorSource>(Vector3d(0.5, 0.0, 0.0), "force");
  auto* none = builder.AddSystem<ConstantVectorSource>(Vector3d::Zero(), "none");
  StateSensorParameters parameters;
  parameters.sample_period = h;
  auto* sensor = builder.AddSystem<StateSensor>(parameters);
  builder.Connect(thrust->get_output_port(), plant->thrust_input());
  builder.Connect(torque->get_output_port(), plant->torque_input());
  builder.Connect(force->get_output_port(), plant->force_quadrotor_input());
  builder.Connect(none->get_output_port(), plant->force_payload_input());
  builder.Connect(plant->state_output(), sensor->state_input());
  auto diagram = builder.Build();
  EXPECT_FALSE(sensor->measured_state_output().direct_feedthrough());

  Simulator sim(*diagram);
  auto measured = [&] {
    return sensor->measured_state_output().Eval(
        diagram->GetSubsystemContext(*sensor, sim.get_context()));
  };
  auto truth = [&] {
    return plant->state_output().Eval(diagram->GetSubsystemContext(*plant, sim.get_context()));
  };
  // Before the first sample: the default initial value, hover at the origin.
  EXPECT_TRUE(
      Identical(measured(), SlungLoadDynamics::MakeState(Vector3d::Zero(), Vector3d::Zero(),
                                                         SlungLoadDynamics::SwingVector::Zero())));
  for (int k = 0; k <= 20; ++k) {
    sim.AdvanceTo(k * h);
    const VectorXd sample = measured();
    ASSERT_TRUE(Identical(sample, truth())) << "k = " << k;
    sim.AdvanceTo((k + 0.7) * h);
    ASSERT_TRUE(Identical(measured(), sample)) << "held, k = " << k;
    ASSERT_GT((truth() - sample).norm(), 1e-6) << "the plant must have moved, k = " << k;
  }
}

TEST(StateSensorTest, NoiseHasTheSpecifiedMeanAndVariancePerChannelAndChannelsAreIndependent) {
  const StateSensorParameters p = NoisyParameters(3);
  const StateSensor sensor(p);
  const VectorXd x = TestState();
  const int n = 20000;
  const Eigen::MatrixXd y = Samples(sensor, x, n);
  Eigen::Matrix<double, 16, Eigen::Dynamic> e(16, n);
  for (int k = 0; k < n; ++k) e.col(k) = Errors(y.col(k), x);
  const double sigma[16] = {
      p.position_std,    p.position_std,         p.position_std,         p.velocity_std,
      p.velocity_std,    p.velocity_std,         p.attitude_std,         p.attitude_std,
      p.attitude_std,    p.angular_velocity_std, p.angular_velocity_std, p.angular_velocity_std,
      p.swing_angle_std, p.swing_angle_std,      p.swing_rate_std,       p.swing_rate_std};
  // Sample mean ~ N(0, σ²/n), sample variance ~ N(σ², 2σ⁴/n), correlation of independent
  // channels ~ N(0, 1/n): five standard errors each (a false alarm ~ 1e-6 per check).
  Eigen::Matrix<double, 16, 1> mean = e.rowwise().mean();
  for (int i = 0; i < 16; ++i) {
    const double s2 = sigma[i] * sigma[i];
    const double variance = (e.row(i).array() - mean[i]).square().sum() / (n - 1);
    EXPECT_NEAR(mean[i], 0.0, 5.0 * sigma[i] / std::sqrt(n)) << "channel " << i;
    EXPECT_NEAR(variance, s2, 5.0 * s2 * std::sqrt(2.0 / n)) << "channel " << i;
  }
  Eigen::MatrixXd z(16, n);
  for (int i = 0; i < 16; ++i) z.row(i) = (e.row(i).array() - mean[i]) / sigma[i];
  const Eigen::MatrixXd correlation = z * z.transpose() / n;
  for (int i = 0; i < 16; ++i) {
    for (int j = 0; j < i; ++j) {
      EXPECT_NEAR(correlation(i, j), 0.0, 5.0 / std::sqrt(n)) << i << ", " << j;
    }
  }
  // The noise of sample k is the documented counter-based draw (channel map in counter_random.h).
  for (int k : {0, 1, 999}) {
    EXPECT_EQ(y(S::kPosition, k), x[S::kPosition] + p.position_std * CounterNormal(3, 100, k));
    EXPECT_EQ(y(S::kAngularVelocity + 2, k),
              x[S::kAngularVelocity + 2] + p.angular_velocity_std * CounterNormal(3, 111, k));
  }
}

TEST(StateSensorTest, MeasuredCableDirectionIsUnitAndItsRateTangent) {
  const StateSensor sensor(NoisyParameters(5));
  const Eigen::MatrixXd y = Samples(sensor, TestState(), 2000);
  for (int k = 0; k < y.cols(); ++k) {
    const Vector3d n = y.col(k).segment<3>(S::kCableDirection);
    const Vector3d n_dot = y.col(k).segment<3>(S::kCableRate);
    ASSERT_NEAR(n.norm(), 1.0, 1e-15);
    ASSERT_NEAR(n.dot(n_dot), 0.0, 1e-15 * n_dot.norm() + 1e-16);
    ASSERT_NEAR(y.col(k).segment<4>(S::kQuaternion).norm(), 1.0, 1e-15);
  }
}

TEST(StateSensorTest, SameSeedGivesTheSameNoiseAndAnotherSeedOtherNoise) {
  const VectorXd x = TestState();
  const Eigen::MatrixXd a = Samples(StateSensor(NoisyParameters(7)), x, 200);
  const Eigen::MatrixXd b = Samples(StateSensor(NoisyParameters(7)), x, 200);
  const Eigen::MatrixXd c = Samples(StateSensor(NoisyParameters(8)), x, 200);
  EXPECT_TRUE((a.array() == b.array()).all());
  for (int k = 0; k < a.cols(); ++k) {
    const auto ea = Errors(a.col(k), x), ec = Errors(c.col(k), x);
    for (int i = 0; i < 16; ++i) ASSERT_NE(ea[i], ec[i]) << "sample " << k << " channel " << i;
  }
}

TEST(StateSensorTest, SampleUpdateDoesNotAllocate) {
  if (!test::kAllocationCounting) GTEST_SKIP() << "allocation counting disabled (sanitizer)";
  const StateSensor sensor(NoisyParameters(1));
  auto context = sensor.CreateDefaultContext();
  sensor.state_input().FixValue(context.get(), TestState());
  VectorXd next(sensor.num_discrete_states());
  sensor.CalcDiscreteUpdate(*context, 0, &next);
  const long before = test::AllocationCount();
  for (int k = 0; k < 100; ++k) {
    sensor.CalcDiscreteUpdate(*context, 0, &next);
    context->get_mutable_discrete_state() = next;
    sensor.measured_state_output().Eval(*context);
  }
  EXPECT_EQ(test::AllocationCount() - before, 0);
}

TEST(StateSensorTest, RejectsInvalidParameters) {
  StateSensorParameters p;
  p.sample_period = 0.0;
  EXPECT_THROW(StateSensor{p}, std::invalid_argument);
  p = {};
  p.swing_rate_std = -1.0;
  try {
    StateSensor sensor(p);
    FAIL() << "a negative std must be rejected";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("swing_rate_std"), std::string::npos) << e.what();
  }
  p = {};
  p.position_std = std::nan("");
  EXPECT_THROW(StateSensor{p}, std::invalid_argument);
  EXPECT_THROW(StateSensor(StateSensorParameters{}, VectorXd::Zero(18)), std::invalid_argument);
}

}  // namespace
}  // namespace slung
