// The controller blocks' ports reproduce the pure laws they wrap.
#include <gtest/gtest.h>

#include <cmath>

#include "systems/controllers/knot_gain_schedule.h"
#include "systems/estimators/mass_estimator.h"
#include "systems/controllers/paper_gain_schedule.h"
#include "systems/controllers/parameter_adaptive_position_controller.h"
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

TEST(MassEstimatorTest, RateSignClampAndFreeze) {
  MassEstimatorOptions o;
  o.initial_estimate = 0.25;
  o.max_estimate = 1.5;
  o.freeze_input = true;
  MassEstimator est(PaperGainSchedule(), o);
  EXPECT_FALSE(est.GetOutputPort("mass_estimate").direct_feedthrough());
  auto context = est.CreateDefaultContext();
  EXPECT_EQ(context->get_continuous_state()(0), 0.25);
  est.GetInputPort("u_q").FixValue(context.get(), Eigen::Vector3d(5.0, -3.0, 0.6));
  est.GetInputPort("freeze").FixValue(context.get(), 0.0);
  Eigen::VectorXd xdot(1);
  est.CalcTimeDerivatives(*context, xdot);
  EXPECT_DOUBLE_EQ(xdot(0), 0.6 / 3.0);  // +k_m u_q,z with k_m = 1/3; x, y ignored
  est.GetInputPort("freeze").FixValue(context.get(), 1.0);
  est.CalcTimeDerivatives(*context, xdot);
  EXPECT_EQ(xdot(0), 0.0);
  est.GetInputPort("freeze").FixValue(context.get(), 0.0);
  // At the lower bound, only inward motion is allowed.
  context->SetContinuousState(Eigen::VectorXd::Constant(1, 0.0));
  est.GetInputPort("u_q").FixValue(context.get(), Eigen::Vector3d(0, 0, -1.0));
  est.CalcTimeDerivatives(*context, xdot);
  EXPECT_EQ(xdot(0), 0.0);
  est.GetInputPort("u_q").FixValue(context.get(), Eigen::Vector3d(0, 0, 1.0));
  est.CalcTimeDerivatives(*context, xdot);
  EXPECT_GT(xdot(0), 0.0);
  // At (or past) the upper bound, likewise; the output is clamped.
  context->SetContinuousState(Eigen::VectorXd::Constant(1, 1.5 + 1e-9));
  est.CalcTimeDerivatives(*context, xdot);
  EXPECT_EQ(xdot(0), 0.0);
  EXPECT_EQ(est.GetOutputPort("mass_estimate").Eval(*context)(0), 1.5);
  context->SetContinuousState(Eigen::VectorXd::Constant(1, -1e-9));
  EXPECT_EQ(est.GetOutputPort("mass_estimate").Eval(*context)(0), 0.0);
  EXPECT_EQ(est.CheckInvariants(*context), "");
  context->SetContinuousState(Eigen::VectorXd::Constant(1, std::nan("")));
  EXPECT_NE(est.CheckInvariants(*context), "");
}

TEST(MassEstimatorTest, GainComesFromTheScheduleAtTheEstimate) {
  std::vector<GainKnot> knots(2);
  knots[0].mass = 0.0;
  knots[0].gains.km = 0.2;
  knots[1].mass = 1.0;
  knots[1].gains.km = 0.6;
  MassEstimator est(KnotGainSchedule(knots, KnotGainSchedule::Interpolation::kPiecewiseLinear));
  EXPECT_NEAR(est.EstimateRate(0.5, 2.0, false), 0.4 * 2.0, 1e-15);
  EXPECT_NEAR(est.EstimateRate(1.0, -1.0, false), -0.6, 1e-15);
  EXPECT_THROW(MassEstimator(PaperGainSchedule(), MassEstimatorOptions{3.0, 2.0, false}),
               std::invalid_argument);
}

}  // namespace
}  // namespace slung
