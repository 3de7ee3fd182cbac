// The paper's closed loop: plant + geometric attitude controller + parameter-adaptive position
// controller + mass estimator (+ drag), built from the library's blocks.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "systems/controllers/geometric_attitude_controller.h"
#include "systems/controllers/paper_gain_schedule.h"
#include "systems/controllers/parameter_adaptive_position_controller.h"
#include "systems/disturbances/drag_disturbance.h"
#include "systems/estimators/mass_estimator.h"
#include "systems/framework/diagram_builder.h"
#include "systems/plant/quadrotor_slung_load_plant.h"
#include "systems/primitives/constant_vector_source.h"
#include "systems/simulation/simulator.h"
#include "systems/trajectories/helix_trajectory.h"
#include "systems/trajectories/set_point_trajectory.h"
#include "tests/systems/controllers/paper_loop_wiring.h"

namespace slung {
namespace {

struct ClosedLoop {
  std::unique_ptr<Diagram> diagram;
  const QuadrotorSlungLoadPlant* plant = nullptr;
  const MassEstimator* estimator = nullptr;
  const Trajectory* trajectory = nullptr;
  const DragDisturbance* drag = nullptr;  // null without drag
};

// `drag` scales the paper's drag law on the quadrotor (0: none).
ClosedLoop Build(double payload_mass, const Eigen::VectorXd& x0,
                 std::unique_ptr<Trajectory> trajectory, double initial_estimate, double drag) {
  SlungLoadParameters params;
  params.payload_mass = payload_mass;
  DiagramBuilder b;
  ClosedLoop loop;
  auto* plant = b.AddSystem<QuadrotorSlungLoadPlant>(params, x0);
  auto* att = b.AddSystem<GeometricAttitudeController>();
  auto* pos =
      b.AddSystem<ParameterAdaptivePositionController>(ControllerModel{}, PaperGainSchedule());
  MassEstimatorOptions eo;
  eo.initial_estimate = initial_estimate;
  auto* est = b.AddSystem<MassEstimator>(PaperGainSchedule(), eo);
  auto* traj = b.AddSystem(std::move(trajectory));
  auto* zero_payload_force =
      b.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Zero(3), "zero_payload_force");
  test::ConnectPaperLoop(&b, *plant, *att, *pos, *est, *traj);
  b.Connect(zero_payload_force->get_output_port(), plant->GetInputPort("force_payload"));
  if (drag > 0.0) {
    DragParameters dp;
    dp.linear *= drag;
    dp.quadratic *= drag;
    auto* d = b.AddSystem<DragDisturbance>(dp);
    b.Connect(plant->GetOutputPort("state"), d->GetInputPort("state"));
    b.Connect(d->GetOutputPort("force"), plant->GetInputPort("force_quadrotor"));
    loop.drag = d;
  } else {
    auto* zero = b.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Zero(3), "zero_drag");
    b.Connect(zero->get_output_port(), plant->GetInputPort("force_quadrotor"));
  }
  loop.plant = plant;
  loop.estimator = est;
  loop.trajectory = traj;
  loop.diagram = b.Build();
  return loop;
}

double Estimate(const ClosedLoop& loop, const Context& root) {
  return loop.diagram->GetSubsystemContext(*loop.estimator, root).get_continuous_state()(0);
}
Eigen::VectorXd PlantState(const ClosedLoop& loop, const Context& root) {
  return loop.diagram->GetSubsystemContext(*loop.plant, root).get_continuous_state();
}

TEST(ClosedLoopTest, HoverWithCorrectEstimateIsAnEquilibrium) {
  for (double mp : {0.5, 1.0}) {
    const Eigen::Vector3d p(1, -2, 3);
    ClosedLoop loop = Build(mp, QuadrotorSlungLoadPlant::MakeState(p),
                            std::make_unique<SetPointTrajectory>(p), mp, /*drag=*/1.0);
    auto context = loop.diagram->CreateDefaultContext();
    Eigen::VectorXd xdot(loop.diagram->num_continuous_states());
    loop.diagram->CalcTimeDerivatives(*context, xdot);
    EXPECT_LT(xdot.lpNorm<Eigen::Infinity>(), 1e-12) << xdot.transpose();
  }
}

// The vertical loop with the estimator, linearised at hover by finite differences of the real
// closed loop, is the 3×3 system of docs/controllers.md:
//   d/dt [e_z, ė_z, m̃] = [[0, 1, 0], [−k_p, −k_d, g/M], [−k_m k_p, −k_m k_d, 0]] [..],
// Hurwitz for Table 2 (the printed −k_m sign flips the last row and is not).
TEST(ClosedLoopTest, VerticalLoopLinearisationAndEstimatorSign) {
  const double mp = 0.5;
  const Eigen::Vector3d p(0, 0, 1);
  ClosedLoop loop = Build(mp, QuadrotorSlungLoadPlant::MakeState(p),
                          std::make_unique<SetPointTrajectory>(p), mp, /*drag=*/0.0);
  auto context = loop.diagram->CreateDefaultContext();
  const int plant_offset =
      loop.diagram->continuous_state_offset(loop.diagram->GetSubsystemIndex(*loop.plant));
  const int est_offset =
      loop.diagram->continuous_state_offset(loop.diagram->GetSubsystemIndex(*loop.estimator));
  const int idx[3] = {plant_offset + SlungLoadState::kPosition + 2,
                      plant_offset + SlungLoadState::kVelocity + 2, est_offset};
  const Eigen::VectorXd x0 = context->get_continuous_state();
  Eigen::Matrix3d jac;
  const double h = 1e-6;
  Eigen::VectorXd fp(x0.size()), fm(x0.size());
  for (int j = 0; j < 3; ++j) {
    Eigen::VectorXd x = x0;
    x(idx[j]) += h;
    context->SetContinuousState(x);
    loop.diagram->CalcTimeDerivatives(*context, fp);
    x(idx[j]) -= 2 * h;
    context->SetContinuousState(x);
    loop.diagram->CalcTimeDerivatives(*context, fm);
    for (int i = 0; i < 3; ++i) jac(i, j) = (fp(idx[i]) - fm(idx[i])) / (2 * h);
  }
  const PositionGains k = PaperGainSchedule().Evaluate(mp);
  const double M = 1.008 + mp;
  const double g = 9.81;
  Eigen::Matrix3d expected;
  expected << 0, 1, 0, -k.kpq.z(), -k.kdq.z(), g / M, k.km * -k.kpq.z(), k.km * -k.kdq.z(), 0;
  EXPECT_LT((jac - expected).norm(), 1e-6) << jac;
  EXPECT_LT(jac.eigenvalues().real().maxCoeff(), -0.1);
  Eigen::Matrix3d printed_sign = expected;
  printed_sign.row(2) *= -1.0;
  EXPECT_GT(printed_sign.eigenvalues().real().maxCoeff(), 0.1);
  // Routh–Hurwitz of λ³ + a2λ² + a1λ + a0 with a2 = k_d, a1 = k_p + c k_m k_d, a0 = c k_m k_p.
  const double c = g / M;
  const double a2 = k.kdq.z(), a1 = k.kpq.z() + c * k.km * k.kdq.z(), a0 = c * k.km * k.kpq.z();
  EXPECT_GT(a2 * a1 - a0, 0.0);
  EXPECT_NEAR(-jac.trace(), a2, 1e-6);
  EXPECT_NEAR(-jac.determinant(), a0, 1e-5);
}

SimulatorConfig TightConfig() {
  SimulatorConfig c;
  c.relative_tolerance = 1e-8;
  c.absolute_tolerance = 1e-10;
  return c;
}

// Eq. (69) with the corrected sign: from m̂ = 0 in a hover with a constant unknown payload, the
// estimate converges to the true mass.
TEST(ClosedLoopTest, EstimatorConvergesToTrueMassInHover) {
  for (double mp : {0.5, 1.0}) {
    const Eigen::Vector3d p(0, 0, 2);
    ClosedLoop loop = Build(mp, QuadrotorSlungLoadPlant::MakeState(p),
                            std::make_unique<SetPointTrajectory>(p), 0.0, /*drag=*/1.0);
    Simulator sim(*loop.diagram, nullptr, TightConfig());
    sim.Initialize();
    sim.AdvanceTo(15.0);
    EXPECT_LT(std::abs(Estimate(loop, sim.get_context()) - mp), 0.01 * mp) << mp;
    sim.AdvanceTo(25.0);
    EXPECT_LT(std::abs(Estimate(loop, sim.get_context()) - mp), 1e-4 * mp) << mp;
    const Eigen::VectorXd x = PlantState(loop, sim.get_context());
    EXPECT_LT((x.segment<3>(0) - p).norm(), 1e-4);
    // Pure vertical motion never excites the swing.
    EXPECT_LT(x.segment<2>(SlungLoadState::kCableDirection).norm(), 1e-9);
  }
}

// The paper's trajectory 1 (Sec. IV-A): from the origin to [1, 1, 1] m with drag, unknown
// payload, m̂(0) = 0. Everything settles: position, swing, and the estimate.
TEST(ClosedLoopTest, PaperTrajectory1SettlesAndEstimatesMass) {
  for (double mp : {0.5, 1.0}) {
    ClosedLoop loop = Build(mp, QuadrotorSlungLoadPlant::MakeState(Eigen::Vector3d::Zero()),
                            std::make_unique<SetPointTrajectory>(Eigen::Vector3d(1, 1, 1)), 0.0,
                            /*drag=*/1.0);
    Simulator sim(*loop.diagram, nullptr, TightConfig());
    sim.Initialize();
    sim.AdvanceTo(40.0);
    const Eigen::VectorXd x = PlantState(loop, sim.get_context());
    EXPECT_LT((x.segment<3>(0) - Eigen::Vector3d(1, 1, 1)).norm(), 1e-2) << mp;
    EXPECT_LT(x.segment<2>(SlungLoadState::kCableDirection).norm(), 1e-2) << mp;
    EXPECT_LT(std::abs(Estimate(loop, sim.get_context()) - mp), 0.01 * mp) << mp;
  }
}

// The paper's trajectory 2 (Sec. IV-B): the helix with drag stays tracked. With no integral
// action in x, y the drag leaves a lag: the error it adds (flight with drag minus flight
// without) points back along the velocity, is a steady periodic response (the same size at two
// late times) and is linear in the drag (twice the drag, twice the error). z drag biases m̂ by
// F_z/g.
TEST(ClosedLoopTest, PaperHelixWithDragLagsInProportionToTheDrag) {
  const double t1 = 35.0, t2 = 40.0;
  for (double mp : {0.5, 1.0}) {
    Eigen::Vector3d error[3][2];      // drag scale 0, 1, 2; at t1, t2
    double late_error = 0.0;          // max ‖e_p‖ over [20, 40] s with the paper's drag
    double estimate[2] = {0.0, 0.0};  // without, with drag
    double drag_z = 0.0;              // F_z on the vehicle at the end, N
    for (int scale = 0; scale < 3; ++scale) {
      ClosedLoop loop = Build(mp, QuadrotorSlungLoadPlant::MakeState(Eigen::Vector3d(1, 0, 0)),
                              std::make_unique<HelixTrajectory>(), 0.0, scale);
      Simulator sim(*loop.diagram, nullptr, TightConfig());
      auto position_error = [&](const Context& root) {
        return Eigen::Vector3d(PlantState(loop, root).segment<3>(0) -
                               loop.trajectory->Evaluate(root.get_time()).position);
      };
      if (scale == 1) {
        sim.set_monitor([&](const Context& root) {
          if (root.get_time() >= 20.0)
            late_error = std::max(late_error, position_error(root).norm());
        });
      }
      sim.Initialize();
      sim.AdvanceTo(t1);
      error[scale][0] = position_error(sim.get_context());
      sim.AdvanceTo(t2);
      error[scale][1] = position_error(sim.get_context());
      if (scale < 2) estimate[scale] = Estimate(loop, sim.get_context());
      if (scale == 1) {
        drag_z = loop.drag->GetOutputPort("force").Eval(
            loop.diagram->GetSubsystemContext(*loop.drag, sim.get_context()))[2];
      }
    }
    const HelixTrajectory helix;
    for (int k = 0; k < 2; ++k) {
      const double t = k == 0 ? t1 : t2;
      const Eigen::Vector3d lag = error[1][k] - error[0][k];
      Eigen::Vector3d direction = helix.Evaluate(t).velocity;
      direction.z() = 0.0;
      direction.normalize();
      EXPECT_GT(lag.norm(), 1e-3) << mp;  // the drag does something
      EXPECT_LT(lag.dot(direction), -0.5 * lag.norm()) << mp << " at " << t;
      const Eigen::Vector3d double_lag = error[2][k] - error[0][k];
      EXPECT_LT((double_lag - 2.0 * lag).norm(), 0.1 * 2.0 * lag.norm()) << mp << " at " << t;
    }
    const double lag1 = (error[1][0] - error[0][0]).norm();
    const double lag2 = (error[1][1] - error[0][1]).norm();
    EXPECT_NEAR(lag1, lag2, 0.05 * lag2) << mp;
    EXPECT_LT(late_error, 0.1) << mp;  // still tracked
    EXPECT_LT(std::abs(estimate[0] - mp), 0.01 * mp) << mp;
    // In the steady climb the vertical balance (m_q + m_hat) g = (m_q + m_p) g - F_z puts the
    // drag into the estimate: m_hat - m_p = -F_z / g, climbing so F_z < 0.
    const double bias = -drag_z / 9.81;
    EXPECT_GT(bias, 0.0);
    EXPECT_NEAR(estimate[1] - mp, bias, 0.25 * bias + 0.01 * std::abs(estimate[0] - mp)) << mp;
  }
}

}  // namespace
}  // namespace slung
