// The paper's position controller block reproduces ParameterAdaptiveControlLaw at its ports.
#include "systems/controllers/parameter_adaptive_position_controller.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "systems/controllers/paper_gain_schedule.h"
#include "systems/math/so3.h"
#include "systems/plant/slung_load_dynamics.h"

namespace slung {
namespace {

TEST(ParameterAdaptivePositionControllerTest, OutputsAreTheLaw) {
  ParameterAdaptivePositionController c(ControllerModel{}, PaperGainSchedule());
  for (const char* name : {"thrust", "desired_attitude", "u_q", "force", "u_l"}) {
    EXPECT_TRUE(c.GetOutputPort(name).direct_feedthrough()) << name;
  }
  EXPECT_EQ(c.GetOutputPort("thrust").size(), 1);
  EXPECT_EQ(c.GetOutputPort("desired_attitude").size(), 9);
  EXPECT_EQ(c.GetOutputPort("u_q").size(), 3);
  // The law's single evaluation is a cache entry, not a port.
  EXPECT_EQ(c.num_output_ports(), 5);
  EXPECT_EQ(c.num_cache_entries(), 1);
  EXPECT_THROW(c.GetOutputPort("packed"), std::out_of_range);
  auto context = c.CreateDefaultContext();
  const Eigen::VectorXd x = SlungLoadDynamics::MakeState(
      Eigen::Vector3d(0.1, -0.2, 0.3), Eigen::Vector3d(0.5, 0.1, -0.2),
      SlungLoadDynamics::SwingVector(0.2, -0.1, 0.3, 0.4),
      QuaternionExp(Eigen::Vector3d(0.1, 0, 0)), Eigen::Vector3d(0.1, 0.2, 0.3));
  Eigen::VectorXd r(9);
  r << 1, 1, 1, 0.1, 0.2, 0.3, -0.1, 0.05, 0.2;
  c.GetInputPort("state").FixValue(context.get(), x);
  c.GetInputPort("reference").FixValue(context.get(), r);
  c.GetInputPort("mass_estimate").FixValue(context.get(), 0.7);
  ReferenceSample ref;
  ref.position = r.segment<3>(0);
  ref.velocity = r.segment<3>(3);
  ref.acceleration = r.segment<3>(6);
  PositionControlOutput expected;
  c.law().Compute(x, ref, 0.7, &expected);
  EXPECT_EQ(c.GetOutputPort("thrust").Eval(*context)(0), expected.thrust);
  EXPECT_EQ(
      Eigen::Map<const Eigen::Matrix3d>(c.GetOutputPort("desired_attitude").Eval(*context).data()),
      expected.desired_attitude);
  EXPECT_EQ(Eigen::Vector3d(c.GetOutputPort("u_q").Eval(*context)), expected.u_q);
  EXPECT_EQ(Eigen::Vector3d(c.GetOutputPort("force").Eval(*context)), expected.force);
  EXPECT_EQ(Eigen::Vector2d(c.GetOutputPort("u_l").Eval(*context)), expected.u_l);
  // Changing an input is seen by every output (no stale cache).
  c.GetInputPort("mass_estimate").FixValue(context.get(), 0.2);
  c.law().Compute(x, ref, 0.2, &expected);
  EXPECT_EQ(c.GetOutputPort("thrust").Eval(*context)(0), expected.thrust);
  EXPECT_EQ(Eigen::Vector3d(c.GetOutputPort("force").Eval(*context)), expected.force);
}

}  // namespace
}  // namespace slung
