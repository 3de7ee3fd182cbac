// The payload mass estimator of eq. (69): rate, sign, clamp, freeze and scheduled gain.
#include "systems/estimators/mass_estimator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "systems/controllers/knot_gain_schedule.h"
#include "systems/controllers/paper_gain_schedule.h"

namespace slung {
namespace {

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

TEST(MassEstimatorTest, HeldWhileTheCableIsSlackWhateverTheFreezeInput) {
  MassEstimatorOptions o;
  o.initial_estimate = 0.4;
  o.freeze_input = true;
  o.cable_taut_input = true;
  MassEstimator est(PaperGainSchedule(), o);
  auto context = est.CreateDefaultContext();
  est.GetInputPort("u_q").FixValue(context.get(), Eigen::Vector3d(0.0, 0.0, 2.0));
  Eigen::VectorXd xdot(1);
  for (double freeze : {0.0, 1.0}) {
    for (double taut : {0.0, 1.0}) {
      est.GetInputPort("freeze").FixValue(context.get(), freeze);
      est.GetInputPort("cable_taut").FixValue(context.get(), taut);
      est.CalcTimeDerivatives(*context, xdot);
      // It adapts only while the cable pulls and the rotors are not saturated.
      if (taut == 1.0 && freeze == 0.0) {
        EXPECT_GT(xdot(0), 0.0);
      } else {
        EXPECT_EQ(xdot(0), 0.0) << "freeze " << freeze << ", taut " << taut;
      }
    }
  }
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
