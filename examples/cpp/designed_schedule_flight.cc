// Composes the closed loop by hand with the designed gain schedule and flies the paper's
// point-to-point task (Sec. IV-A) with a 1 kg payload of unknown mass (m̂(0) = 0), in drag.
//   example_designed_schedule_flight [SCHEDULE.yaml]   (default examples/schedules/designed.yaml)
// Prints the position error, swing and mass estimate every 2 s. Exit 0 if the vehicle settles
// within 5 cm of the target and the estimate within 5 % of the true mass.
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>

#include "config/gain_schedule_yaml.h"
#include "systems/controllers/geometric_attitude_controller.h"
#include "systems/controllers/parameter_adaptive_position_controller.h"
#include "systems/disturbances/drag_disturbance.h"
#include "systems/estimators/mass_estimator.h"
#include "systems/framework/diagram_builder.h"
#include "systems/plant/quadrotor_slung_load_plant.h"
#include "systems/primitives/constant_vector_source.h"
#include "systems/primitives/vector_log_sink.h"
#include "systems/simulation/simulator.h"
#include "systems/trajectories/set_point_trajectory.h"

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : "examples/schedules/designed.yaml";
  try {
    const auto schedule = slung::LoadGainSchedule(path);
    slung::SlungLoadParameters vehicle;  // the paper's quadrotor, L = 1 m
    vehicle.payload_mass = 1.0;          // true mass; the controller starts from m̂ = 0
    const Eigen::Vector3d target(1.0, 1.0, 1.0);

    slung::DiagramBuilder builder;
    auto* plant = builder.AddSystem<slung::QuadrotorSlungLoadPlant>(
        vehicle, slung::QuadrotorSlungLoadPlant::MakeState(Eigen::Vector3d::Zero()), "plant");
    auto* trajectory = builder.AddSystem<slung::SetPointTrajectory>(target);
    slung::ControllerModel model;  // m_q, L, g, heading: the paper's values
    auto* position =
        builder.AddSystem<slung::ParameterAdaptivePositionController>(model, *schedule);
    auto* estimator = builder.AddSystem<slung::MassEstimator>(*schedule);
    auto* attitude = builder.AddSystem<slung::GeometricAttitudeController>(
        slung::GeometricAttitudeControllerOptions{});
    auto* drag = builder.AddSystem<slung::DragDisturbance>(slung::DragParameters{});
    auto* no_payload_force =
        builder.AddSystem<slung::ConstantVectorSource>(Eigen::VectorXd::Zero(3), "payload_force");
    auto* log = builder.AddSystem<slung::VectorLogSink>(19, 2.0);

    builder.Connect(plant->state_output(), position->GetInputPort("state"));
    builder.Connect(trajectory->get_output_port(), position->GetInputPort("reference"));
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
    builder.Connect(plant->state_output(), log->get_input_port());
    auto diagram = builder.Build("designed_schedule_flight");

    slung::Simulator simulator(*diagram);
    std::printf("schedule: %s (%s)\n", path.c_str(), schedule->description().c_str());
    double estimate = 0.0;
    for (double t = 2.0; t <= 20.0 + 1e-9; t += 2.0) {
      simulator.AdvanceTo(t);
      estimate = estimator->GetOutputPort("mass_estimate")
                     .Eval(diagram->GetSubsystemContext(*estimator, simulator.get_context()))[0];
    }
    const slung::TimeSeries& states = log->FindLog(simulator.get_context());
    for (int k = 0; k < states.size(); ++k) {
      const Eigen::VectorXd s = states.row(k);
      const double n_xy = std::hypot(s[6], s[7]);  // horizontal part of the cable direction
      std::printf("t=%5.1f s  |e_p| = %.4f m  swing = %.4f rad\n", states.time(k),
                  (s.head<3>() - target).norm(), std::asin(std::min(1.0, n_xy)));
    }
    const double error = (states.row(states.size() - 1).head<3>() - target).norm();
    std::printf("final |e_p| = %.2e m, mass estimate %.4f kg (true %.1f kg)\n", error, estimate,
                vehicle.payload_mass);
    return error < 0.05 && std::abs(estimate - vehicle.payload_mass) < 0.05 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}
