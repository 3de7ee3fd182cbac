// The sliding-mode controller block: the gains it refuses, and its surface reaching and
// staying in the boundary layer when it flies the plant.
#include "systems/baseline/sliding_mode_controller.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "systems/baseline/sliding_mode_design.h"
#include "systems/controllers/geometric_attitude_controller.h"
#include "systems/controllers/paper_gain_schedule.h"
#include "systems/disturbances/drag_disturbance.h"
#include "systems/estimators/mass_estimator.h"
#include "systems/framework/diagram_builder.h"
#include "systems/plant/quadrotor_slung_load_plant.h"
#include "systems/plant/slung_load_dynamics.h"
#include "systems/primitives/constant_vector_source.h"
#include "systems/primitives/vector_log_sink.h"
#include "systems/simulation/simulator.h"
#include "systems/trajectories/set_point_trajectory.h"
#include "tests/systems/baseline/manual_sliding_mode_design.h"

namespace slung {
namespace {

using test::ManualDesign;
constexpr double kG = test::kSmcGravity;
constexpr double kL = test::kSmcCableLength;

// Gains for which the block's decoupling matrix M is singular at hover, or with no
// boundary layer, are refused when the block is made.
TEST(SlidingModeControllerTest, RejectsGainsThatMakeTheBlockSingular) {
  SlidingModeGains g = DesignSlidingModeGains(ManualDesign(), kL, kG);
  g.swing_rate = kL;  // M singular at hover
  EXPECT_THROW(SlidingModeController(ControllerModel{}, g), std::invalid_argument);
  g = DesignSlidingModeGains(ManualDesign(), kL, kG);
  g.boundary_layer.x() = 0.0;
  EXPECT_THROW(SlidingModeController(ControllerModel{}, g), std::invalid_argument);
}

struct LayerRun {
  TimeSeries surface;  // s (3)
  Eigen::Vector3d layer;
};

// Plant + SMC (unshaped set point) + mass estimator + attitude controller + drag, logging s.
LayerRun FlyAndLogSurface(double payload_mass, double initial_estimate,
                          const Eigen::Vector3d& initial_velocity,
                          const SlungLoadDynamics::SwingVector& swing) {
  SlungLoadParameters params;
  params.payload_mass = payload_mass;
  const PaperGainSchedule schedule;
  const SlidingModeDesign design =
      MatchVarParamAtHover(schedule.Evaluate(0.75), kL, kG, SlidingModeDesign{}.switching_gain);
  const SlidingModeGains gains = DesignSlidingModeGains(design, kL, kG);
  DiagramBuilder b;
  auto* plant = b.AddSystem<QuadrotorSlungLoadPlant>(
      params, SlungLoadDynamics::MakeState(Eigen::Vector3d::Zero(), initial_velocity, swing));
  auto* trajectory = b.AddSystem<SetPointTrajectory>(Eigen::Vector3d(1.0, 1.0, 1.0));
  auto* smc = b.AddSystem<SlidingModeController>(ControllerModel{}, gains);
  MassEstimatorOptions eo;
  eo.initial_estimate = initial_estimate;
  auto* estimator = b.AddSystem<MassEstimator>(schedule, eo);
  auto* attitude = b.AddSystem<GeometricAttitudeController>();
  auto* drag = b.AddSystem<DragDisturbance>(DragParameters{});
  auto* payload_force = b.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Zero(3), "fl");
  auto* log = b.AddSystem<VectorLogSink>(3, 1e-3, std::vector<std::string>{"sx", "sy", "sz"});
  b.Connect(plant->state_output(), smc->GetInputPort("state"));
  b.Connect(trajectory->get_output_port(), smc->GetInputPort("reference"));
  b.Connect(estimator->GetOutputPort("mass_estimate"), smc->GetInputPort("mass_estimate"));
  b.Connect(smc->GetOutputPort("u_q"), estimator->GetInputPort("u_q"));
  b.Connect(plant->state_output(), attitude->GetInputPort("state"));
  b.Connect(smc->GetOutputPort("desired_attitude"), attitude->GetInputPort("desired_attitude"));
  b.Connect(smc->GetOutputPort("thrust"), plant->thrust_input());
  b.Connect(attitude->GetOutputPort("torque"), plant->torque_input());
  b.Connect(plant->state_output(), drag->GetInputPort("state"));
  b.Connect(drag->GetOutputPort("force"), plant->force_quadrotor_input());
  b.Connect(payload_force->get_output_port(), plant->force_payload_input());
  b.Connect(smc->GetOutputPort("surface"), log->get_input_port());
  auto diagram = b.Build();
  Simulator sim(*diagram);
  sim.AdvanceTo(15.0);
  return {log->FindLog(sim.get_context()), gains.boundary_layer};
}

// Starting well outside the boundary layer (a velocity error, a swinging payload, an
// underestimated payload), every surface reaches its layer |s_i| ≤ φ_i and then stays in it:
// the switching gain K exceeds the model error the layer has to absorb (mass error, drag,
// attitude lag), so ṡ·sign(s) < 0 on the layer's edge.
TEST(SlidingModeControllerTest, SurfaceStaysInTheBoundaryLayerAfterReaching) {
  struct Case {
    double mass, estimate;
    Eigen::Vector3d velocity;
    SlungLoadDynamics::SwingVector swing;
  };
  const std::vector<Case> cases = {
      {0.5, 0.5, Eigen::Vector3d(1.5, -1.0, 3.0), SlungLoadDynamics::SwingVector(0.3, -0.2, 0, 0)},
      {1.0, 0.6, Eigen::Vector3d(-2.0, 1.5, -1.5),
       SlungLoadDynamics::SwingVector(-0.2, 0.3, 0.5, 0)},
  };
  for (const Case& c : cases) {
    const LayerRun run = FlyAndLogSurface(c.mass, c.estimate, c.velocity, c.swing);
    const TimeSeries& s = run.surface;
    ASSERT_GT(s.size(), 1000);
    for (int i = 0; i < 3; ++i) {
      EXPECT_GT(std::abs(s.value(0, i)), 1.5 * run.layer[i]) << "axis " << i << " starts inside";
      int reach = -1;
      for (int k = 0; k < s.size(); ++k) {
        if (std::abs(s.value(k, i)) <= run.layer[i]) {
          reach = k;
          break;
        }
      }
      ASSERT_GE(reach, 0) << "axis " << i << " never reaches its layer";
      EXPECT_LT(s.time(reach), 5.0) << "axis " << i;
      double worst = 0.0;
      for (int k = reach; k < s.size(); ++k) {
        worst = std::max(worst, std::abs(s.value(k, i)) / run.layer[i]);
      }
      EXPECT_LE(worst, 1.0 + 1e-6)
          << "axis " << i << " leaves the layer after t = " << s.time(reach);
      // And the layer is not trivially large: s decays well inside it by the end.
      EXPECT_LT(std::abs(s.value(s.size() - 1, i)), 0.05 * run.layer[i]) << "axis " << i;
    }
  }
}

}  // namespace
}  // namespace slung
