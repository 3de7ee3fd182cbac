// The control hot paths (gain schedules, control laws, every block's output and derivative
// callbacks inside a full closed loop) do not allocate.
//
// tests/common/allocation_counter.h counts malloc and operator new; sanitizer builds intercept
// these themselves, so the counting is disabled there.

#include <gtest/gtest.h>

#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>

#include "systems/controllers/geometric_attitude_controller.h"
#include "systems/controllers/knot_gain_schedule.h"
#include "systems/controllers/paper_gain_schedule.h"
#include "systems/controllers/parameter_adaptive_position_controller.h"
#include "systems/disturbances/drag_disturbance.h"
#include "systems/estimators/mass_estimator.h"
#include "systems/framework/diagram_builder.h"
#include "systems/math/so3.h"
#include "systems/plant/quadrotor_slung_load_plant.h"
#include "systems/primitives/constant_vector_source.h"
#include "systems/trajectories/helix_trajectory.h"
#include "systems/trajectories/minimum_jerk_trajectory.h"
#include "tests/common/allocation_counter.h"
#include "tests/systems/controllers/paper_loop_wiring.h"

namespace slung {
namespace {

using CountAllocations = test::AllocationScope;

// A macro, not a function: GTEST_SKIP() returns from the function it is written in.
#define SLUNG_SKIP_IF_NOT_COUNTING()                                  \
  if (!SLUNG_COUNT_ALLOCATIONS) {                                     \
    GTEST_SKIP() << "allocation counting disabled (sanitizer build)"; \
  }

TEST(ControlAllocationTest, CountingWorks) {
  SLUNG_SKIP_IF_NOT_COUNTING();
  CountAllocations c;
  Eigen::VectorXd v(100);
  v.setZero();
  EXPECT_GT(c.count(), 0);
}

TEST(ControlAllocationTest, PureLawsDoNotAllocate) {
  SLUNG_SKIP_IF_NOT_COUNTING();
  const PaperGainSchedule paper;
  const auto linear = KnotGainSchedule::Sample(paper, {0.0, 0.5, 1.0, 2.0},
                                               KnotGainSchedule::Interpolation::kPiecewiseLinear);
  const auto cubic = KnotGainSchedule::Sample(paper, {0.0, 0.5, 1.0, 2.0},
                                              KnotGainSchedule::Interpolation::kMonotoneCubic);
  const ParameterAdaptiveControlLaw law(ControllerModel{}, cubic);
  const ParameterAdaptiveControlLaw::StateVector x =
      SlungLoadDynamics::MakeState(Eigen::Vector3d(0.1, 0.2, 0.3), Eigen::Vector3d(0.3, -0.1, 0.2),
                                   SlungLoadDynamics::SwingVector(0.1, 0.2, -0.3, 0.1));
  const AttitudeGains ag = AttitudeGains::FromBandwidth(Eigen::Vector3d(1, 1, 2));
  const Eigen::Matrix3d r = ExpSO3(Eigen::Vector3d(0.1, 2.0, -0.5));
  ReferenceSample ref;
  PositionControlOutput out;
  double sink = 0.0;
  CountAllocations count;
  for (int i = 0; i < 100; ++i) {
    const double m = 0.03 * i;
    sink += paper.Evaluate(m).km + linear.Evaluate(m).kdq(0) + cubic.Evaluate(m).kpl(1);
    law.Compute(x, ref, m, &out);
    sink += out.thrust;
    sink += GeometricAttitudeController::ComputeTorque(
                ag, Eigen::Vector3d(1, 1, 2), r, Eigen::Vector3d(0.1, 0.2, 0.3),
                out.desired_attitude, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero())
                .norm();
    sink += LogSO3(r).norm() + DragDisturbance::Force(DragParameters{}, x.segment<3>(3)).norm();
  }
  EXPECT_EQ(count.count(), 0);
  EXPECT_TRUE(std::isfinite(sink));
}

TEST(ControlAllocationTest, ClosedLoopRightHandSideDoesNotAllocate) {
  SLUNG_SKIP_IF_NOT_COUNTING();
  for (int variant = 0; variant < 2; ++variant) {
    DiagramBuilder b;
    SlungLoadParameters params;
    auto* plant = b.AddSystem<QuadrotorSlungLoadPlant>(
        params, QuadrotorSlungLoadPlant::MakeState(Eigen::Vector3d(0, 0, 0), 0.2, -0.1, 0.3, 0.1));
    GeometricAttitudeControllerOptions ao;
    ao.desired_rates_input = variant == 1;
    auto* att = b.AddSystem<GeometricAttitudeController>(ao);
    auto* pos = b.AddSystem<ParameterAdaptivePositionController>(
        ControllerModel{},
        KnotGainSchedule::Sample(PaperGainSchedule(), {0.0, 1.0, 2.0},
                                 KnotGainSchedule::Interpolation::kMonotoneCubic));
    MassEstimatorOptions eo;
    eo.freeze_input = variant == 1;
    auto* est = b.AddSystem<MassEstimator>(PaperGainSchedule(), eo);
    Trajectory* traj;
    if (variant == 0) {
      traj = b.AddSystem<MinimumJerkTrajectory>(
          std::vector<Waypoint>{{0.0, {0, 0, 0}}, {2.0, {1, 1, 1}}, {5.0, {0, 1, 2}}});
    } else {
      traj = b.AddSystem<HelixTrajectory>();
    }
    DragParameters dp;
    dp.wind_input = variant == 1;
    auto* drag = b.AddSystem<DragDisturbance>(dp);
    auto* zero3 = b.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Zero(3), "zero3");
    test::ConnectPaperLoop(&b, *plant, *att, *pos, *est, *traj);
    b.Connect(plant->GetOutputPort("state"), drag->GetInputPort("state"));
    b.Connect(drag->GetOutputPort("force"), plant->GetInputPort("force_quadrotor"));
    b.Connect(zero3->get_output_port(), plant->GetInputPort("force_payload"));
    if (variant == 1) {
      auto* rates = b.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Zero(6), "rates");
      auto* wind = b.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Constant(3, 0.5), "wind");
      auto* freeze = b.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Zero(1), "freeze");
      b.Connect(rates->get_output_port(), att->GetInputPort("desired_rates"));
      b.Connect(wind->get_output_port(), drag->GetInputPort("wind"));
      b.Connect(freeze->get_output_port(), est->GetInputPort("freeze"));
    }
    auto diagram = b.Build();
    auto context = diagram->CreateDefaultContext();
    Eigen::VectorXd xdot(diagram->num_continuous_states());
    diagram->CalcTimeDerivatives(*context, xdot);  // warm-up: first evaluation may size caches
    const Eigen::VectorXd x0 = context->get_continuous_state();
    const Context& pos_context = diagram->GetSubsystemContext(*pos, *context);
    double sink = 0.0;
    {
      CountAllocations count;
      for (int i = 0; i < 50; ++i) {
        context->SetTime(0.1 * i);
        context->get_mutable_continuous_state()(2) = x0(2) + 0.01 * i;
        diagram->CalcTimeDerivatives(*context, xdot);
        sink += xdot.sum() + pos->GetOutputPort("force").Eval(pos_context)(0) +
                pos->GetOutputPort("u_l").Eval(pos_context)(1);
      }
      EXPECT_EQ(count.count(), 0) << "variant " << variant;
    }
    EXPECT_TRUE(std::isfinite(sink));
  }
}

}  // namespace
}  // namespace slung
