// docs/tutorial.md: the closed loop of `slung simulate` wired by hand from the systems layer
// alone (no YAML): the plant, the paper's position controller with Table 2's gain schedule,
// the mass estimator, the geometric attitude controller and drag, flying the paper's
// point-to-point task (Sec. IV-A) with a 1 kg payload the controller does not know.
//   example_first_closed_loop
// Prints the flight every 4 s; exit 0 if the vehicle ends within 2 cm of the target and the
// estimate within 1 % of the true mass.
#include <cmath>
#include <cstdio>

#include "systems/controllers/geometric_attitude_controller.h"
#include "systems/controllers/paper_gain_schedule.h"
#include "systems/controllers/parameter_adaptive_position_controller.h"
#include "systems/disturbances/drag_disturbance.h"
#include "systems/estimators/mass_estimator.h"
#include "systems/framework/diagram_builder.h"
#include "systems/plant/quadrotor_slung_load_plant.h"
#include "systems/primitives/constant_vector_source.h"
#include "systems/simulation/simulator.h"
#include "systems/trajectories/set_point_trajectory.h"

int main() {
  using namespace slung;
  // 1. The blocks. Each is a const System; its state lives in the Context made later.
  SlungLoadParameters vehicle;  // the paper's quadrotor and a 1 m cable
  vehicle.payload_mass = 1.0;   // the true mass: only the plant knows it
  const Eigen::Vector3d target(1.0, 1.0, 1.0);
  const PaperGainSchedule table2;  // the gains of Table 2 as functions of the estimate

  DiagramBuilder builder;
  auto* plant = builder.AddSystem<QuadrotorSlungLoadPlant>(
      vehicle, QuadrotorSlungLoadPlant::MakeState(Eigen::Vector3d::Zero()), "plant");
  auto* reference = builder.AddSystem<SetPointTrajectory>(target);
  auto* position =
      builder.AddSystem<ParameterAdaptivePositionController>(ControllerModel{}, table2);
  auto* estimator = builder.AddSystem<MassEstimator>(table2);  // eq. (69), m̂(0) = 0
  auto* attitude =
      builder.AddSystem<GeometricAttitudeController>(GeometricAttitudeControllerOptions{});
  auto* drag = builder.AddSystem<DragDisturbance>(DragParameters{});  // eq. (94), no wind
  auto* no_payload_force =
      builder.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Zero(3), "payload_force");

  // 2. The wires, as in docs/architecture.md §1. Every input must be connected.
  builder.Connect(plant->state_output(), position->GetInputPort("state"));
  builder.Connect(reference->get_output_port(), position->GetInputPort("reference"));
  builder.Connect(estimator->GetOutputPort("mass_estimate"),
                  position->GetInputPort("mass_estimate"));
  builder.Connect(position->GetOutputPort("u_q"), estimator->GetInputPort("u_q"));
  builder.Connect(plant->state_output(), attitude->GetInputPort("state"));
  builder.Connect(position->GetOutputPort("desired_attitude"),
                  attitude->GetInputPort("desired_attitude"));
  builder.Connect(position->GetOutputPort("thrust"), plant->thrust_input());
  builder.Connect(attitude->GetOutputPort("torque"), plant->torque_input());
  builder.Connect(plant->state_output(), drag->GetInputPort("state"));
  builder.Connect(drag->GetOutputPort("force"), plant->force_quadrotor_input());
  builder.Connect(no_payload_force->get_output_port(), plant->force_payload_input());
  const auto diagram = builder.Build("first_closed_loop");

  // 3. Fly: the Simulator owns the Context and integrates with CVODE.
  Simulator simulator(*diagram);
  double error = 0.0, estimate = 0.0;
  for (double t = 0.0; t <= 20.0 + 1e-9; t += 4.0) {
    simulator.AdvanceTo(t);
    const Context& context = simulator.get_context();
    const Eigen::VectorXd& x =
        plant->state_output().Eval(diagram->GetSubsystemContext(*plant, context));
    estimate = estimator->GetOutputPort("mass_estimate")
                   .Eval(diagram->GetSubsystemContext(*estimator, context))[0];
    error = (x.head<3>() - target).norm();
    const double swing =
        plant->swing_output().Eval(diagram->GetSubsystemContext(*plant, context))[0];
    std::printf("t = %4.1f s  |e_p| = %.4f m  alpha = %+.4f rad  m_hat = %.4f kg\n", t, error,
                swing, estimate);
  }
  return error < 0.02 && std::abs(estimate - vehicle.payload_mass) < 0.01 ? 0 : 1;
}
