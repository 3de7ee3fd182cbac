#include "closed_loop/closed_loop.h"

#include <algorithm>
#include <stdexcept>

#include "closed_loop/flight_log_channels.h"
#include "config/smc_setup.h"
#include "systems/actuators/rotor_mixer.h"
#include "systems/baseline/input_shaper.h"
#include "systems/baseline/sliding_mode_controller.h"
#include "systems/controllers/geometric_attitude_controller.h"
#include "systems/estimators/mass_estimator.h"
#include "systems/controllers/parameter_adaptive_position_controller.h"
#include "systems/disturbances/drag_disturbance.h"
#include "systems/disturbances/wind_model.h"
#include "systems/estimators/swing_kalman_filter.h"
#include "systems/framework/diagram_builder.h"
#include "systems/primitives/constant_vector_source.h"
#include "systems/primitives/zero_order_hold.h"
#include "systems/sensors/state_sensor.h"
#include "systems/trajectories/helix_trajectory.h"
#include "systems/trajectories/minimum_jerk_trajectory.h"
#include "systems/trajectories/set_point_trajectory.h"

namespace slung {

Eigen::VectorXd InitialPlantState(const Scenario& s) {
  SlungLoadDynamics::SwingVector swing;
  swing << s.initial_swing[0], s.initial_swing[1], s.initial_swing_rate[0], s.initial_swing_rate[1];
  return QuadrotorSlungLoadPlant::MakeState(s.initial_position, s.initial_velocity, swing,
                                            s.initial_quaternion, s.initial_body_rates);
}

namespace {

// s: how often the estimator's freeze flag samples the rotors' saturation without sampled
// measurement (docs/real-conditions.md).
constexpr double kSaturationCheckPeriod = 0.005;

std::unique_ptr<Trajectory> MakeTrajectory(const TrajectorySpec& spec) {
  switch (spec.type) {
    case TrajectorySpec::Type::kSetPoint:
      return std::make_unique<SetPointTrajectory>(spec.set_point);
    case TrajectorySpec::Type::kHelix:
      return std::make_unique<HelixTrajectory>(spec.helix);
    case TrajectorySpec::Type::kMinimumJerk:
      return std::make_unique<MinimumJerkTrajectory>(spec.waypoints);
  }
  throw std::logic_error("unknown trajectory type");
}

}  // namespace

ClosedLoop BuildClosedLoop(const Scenario& s, bool log) {
  if (!s.gain_schedule) throw std::invalid_argument("BuildClosedLoop: scenario has no schedule");
  ClosedLoop loop;
  DiagramBuilder builder;
  auto* plant =
      builder.AddSystem<QuadrotorSlungLoadPlant>(s.vehicle, InitialPlantState(s), "plant");
  auto* trajectory = builder.AddSystem(MakeTrajectory(s.trajectory));

  ControllerModel model;
  model.quadrotor_mass = s.vehicle.quadrotor_mass;
  model.cable_length = s.vehicle.cable_length;
  model.gravity = s.vehicle.gravity;
  model.heading = s.heading;
  // The position controller: the paper's var-param law, or the SMC baseline reading the
  // shaped reference (the logged reference stays the unshaped task, so errors are measured
  // against what was asked for).
  LeafSystem* position = nullptr;
  const OutputPort* reference_for_controller = &trajectory->get_output_port();
  if (s.controller == ControllerType::kSmc) {
    position = builder.AddSystem<SlidingModeController>(model, ResolveSmcGains(s));
    const ResolvedShaper shaper = ResolveSmcShaper(s);
    // Before t = 0 the reference is taken to be the initial state at rest, so a set point
    // away from p_0 is a step the shaper splits up.
    Eigen::VectorXd initial_reference = Eigen::VectorXd::Zero(Trajectory::kSize);
    initial_reference.segment<3>(Trajectory::kPosition) = s.initial_position;
    initial_reference.segment<3>(Trajectory::kVelocity) = s.initial_velocity;
    auto* input_shaper =
        builder.AddSystem<InputShaper>(Trajectory::kSize, shaper.impulses, shaper.sample_period,
                                       initial_reference, 0.0, "reference_shaper");
    builder.Connect(trajectory->get_output_port(), input_shaper->GetInputPort("u"));
    reference_for_controller = &input_shaper->GetOutputPort("y");
  } else {
    position = builder.AddSystem<ParameterAdaptivePositionController>(model, *s.gain_schedule);
  }
  MassEstimatorOptions estimator_options;
  estimator_options.initial_estimate = s.initial_mass_estimate;
  estimator_options.max_estimate = s.max_mass_estimate;
  estimator_options.freeze_input = s.rotors.enabled && s.rotors.freeze_estimator_when_saturated;
  auto* estimator = builder.AddSystem<MassEstimator>(*s.gain_schedule, estimator_options);

  GeometricAttitudeControllerOptions attitude_options;
  attitude_options.inertia_diagonal = s.vehicle.inertia_diagonal;
  attitude_options.use_default_gains = false;
  attitude_options.gains = AttitudeGains::FromBandwidth(
      s.vehicle.inertia_diagonal, s.attitude_natural_frequency, s.attitude_damping_ratio);
  auto* attitude = builder.AddSystem<GeometricAttitudeController>(attitude_options);

  // Wind reaches the vehicle (and optionally the payload) through the drag law.
  const OutputPort* wind = nullptr;
  if (s.wind.enabled) {
    DrydenParameters dryden = s.wind.dryden;
    dryden.seed = s.seed;
    wind = &builder.AddSystem<WindModel>(s.wind.mean, dryden, s.wind.gusts, "wind")
                ->GetOutputPort("wind");
  }
  const OutputPort* quadrotor_force = nullptr;
  if (s.drag_enabled) {
    DragParameters drag;
    drag.linear = s.drag_mu1;
    drag.quadratic = s.drag_mu2;
    drag.wind_input = wind != nullptr;
    auto* disturbance = builder.AddSystem<DragDisturbance>(drag);
    builder.Connect(plant->state_output(), disturbance->GetInputPort("state"));
    if (wind) builder.Connect(*wind, disturbance->GetInputPort("wind"));
    quadrotor_force = &disturbance->GetOutputPort("force");
  } else {
    quadrotor_force = &builder.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Zero(3), "no_drag")
                           ->get_output_port();
  }
  const OutputPort* payload_force = nullptr;
  if (s.wind.enabled && s.wind.payload_drag) {
    DragParameters drag;
    drag.linear = s.wind.payload_mu1;
    drag.quadratic = s.wind.payload_mu2;
    drag.wind_input = true;
    drag.on_payload = true;
    auto* disturbance = builder.AddSystem<DragDisturbance>(drag, "payload_drag");
    builder.Connect(plant->payload_output(), disturbance->GetInputPort("payload"));
    builder.Connect(*wind, disturbance->GetInputPort("wind"));
    payload_force = &disturbance->GetOutputPort("force");
  } else {
    payload_force =
        &builder.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Zero(3), "payload_force")
             ->get_output_port();
  }

  // What the controllers see: the true state, or a sampled noisy measurement (with the swing
  // from a Kalman filter); and what they command: continuous, or sampled and held.
  const OutputPort* measured_state = &plant->state_output();
  // The attitude loop reads only q and Ω: it takes them straight from the sensor, a period
  // fresher than the filter's pass-through (docs/measurement.md §4).
  const OutputPort* attitude_state = &plant->state_output();
  const OutputPort* thrust = &position->GetOutputPort("thrust");
  const OutputPort* torque = &attitude->GetOutputPort("torque");
  if (s.measurement.enabled) {
    const MeasurementSpec& m = s.measurement;
    StateSensorParameters sensor_parameters = m.sensor;
    sensor_parameters.seed = s.seed;
    auto* sensor = builder.AddSystem<StateSensor>(sensor_parameters, InitialPlantState(s));
    builder.Connect(plant->state_output(), sensor->state_input());
    measured_state = &sensor->measured_state_output();
    attitude_state = measured_state;
    if (m.swing_kalman_filter) {
      SwingKalmanFilterParameters filter;
      filter.cable_length = s.vehicle.cable_length;
      filter.gravity = s.vehicle.gravity;
      filter.sample_period = m.sensor.sample_period;
      filter.angle_std = m.sensor.swing_angle_std;
      filter.process_noise = m.process_noise;
      filter.initial_angle_std = m.initial_angle_std;
      filter.initial_rate_std = m.initial_rate_std;
      auto* swing_filter = builder.AddSystem<SwingKalmanFilter>(filter, InitialPlantState(s));
      builder.Connect(*measured_state, swing_filter->measured_state_input());
      builder.Connect(plant->acceleration_output(), swing_filter->acceleration_input());
      measured_state = &swing_filter->state_output();
    }
    if (m.hold_controls) {
      auto* thrust_hold =
          builder.AddSystem<ZeroOrderHold>(m.sensor.sample_period, 1, "thrust_hold");
      auto* torque_hold =
          builder.AddSystem<ZeroOrderHold>(m.sensor.sample_period, 3, "torque_hold");
      builder.Connect(*thrust, thrust_hold->GetInputPort("u"));
      builder.Connect(*torque, torque_hold->GetInputPort("u"));
      thrust = &thrust_hold->GetOutputPort("y");
      torque = &torque_hold->GetOutputPort("y");
    }
  }
  const OutputPort* commanded_thrust = thrust;
  const OutputPort* commanded_torque = torque;

  // What reaches the plant: the commanded wrench, or what the rotors make of it.
  const OutputPort* saturated = nullptr;
  if (s.rotors.enabled) {
    // The lagged rotors start at what the controller asks for at rest: its hover thrust
    // (m_q + m̂(0)) g shared by four, within the limits.
    RotorConfiguration configuration = s.rotors.configuration;
    configuration.initial_thrust =
        std::clamp((s.vehicle.quadrotor_mass + s.initial_mass_estimate) * s.vehicle.gravity / 4.0,
                   configuration.min_thrust, configuration.max_thrust);
    auto* rotors = builder.AddSystem<RotorMixer>(configuration, "rotors");
    builder.Connect(*thrust, rotors->GetInputPort("thrust"));
    builder.Connect(*torque, rotors->GetInputPort("torque"));
    thrust = &rotors->GetOutputPort("thrust");
    torque = &rotors->GetOutputPort("torque");
    saturated = &rotors->GetOutputPort("saturated");
    if (estimator_options.freeze_input) {
      // The flight computer checks saturation once per control period: a continuous freeze
      // switch would chatter on the saturation boundary (Filippov sliding) and stall CVODE.
      const double period =
          s.measurement.enabled ? s.measurement.sensor.sample_period : kSaturationCheckPeriod;
      auto* check = builder.AddSystem<ZeroOrderHold>(period, 1, "saturation_check");
      builder.Connect(*saturated, check->GetInputPort("u"));
      builder.Connect(check->GetOutputPort("y"), estimator->GetInputPort("freeze"));
    }
    loop.rotors = rotors;
  }

  builder.Connect(*measured_state, position->GetInputPort("state"));
  builder.Connect(*reference_for_controller, position->GetInputPort("reference"));
  builder.Connect(estimator->GetOutputPort("mass_estimate"),
                  position->GetInputPort("mass_estimate"));
  builder.Connect(position->GetOutputPort("u_q"), estimator->GetInputPort("u_q"));
  builder.Connect(*attitude_state, attitude->GetInputPort("state"));
  builder.Connect(position->GetOutputPort("desired_attitude"),
                  attitude->GetInputPort("desired_attitude"));
  builder.Connect(*thrust, plant->thrust_input());
  builder.Connect(*torque, plant->torque_input());
  builder.Connect(*quadrotor_force, plant->force_quadrotor_input());
  builder.Connect(*payload_force, plant->force_payload_input());

  if (log) {
    auto* channels = builder.AddSystem<FlightLogChannels>();
    builder.Connect(plant->state_output(), channels->GetInputPort("state"));
    builder.Connect(plant->swing_output(), channels->GetInputPort("swing"));
    builder.Connect(plant->payload_output(), channels->GetInputPort("payload"));
    builder.Connect(plant->tension_output(), channels->GetInputPort("tension"));
    builder.Connect(*commanded_thrust, channels->GetInputPort("thrust"));
    builder.Connect(*commanded_torque, channels->GetInputPort("torque"));
    builder.Connect(*measured_state, channels->GetInputPort("measured_state"));
    builder.Connect(*quadrotor_force, channels->GetInputPort("force_quadrotor"));
    builder.Connect(estimator->GetOutputPort("mass_estimate"),
                    channels->GetInputPort("mass_estimate"));
    builder.Connect(trajectory->get_output_port(), channels->GetInputPort("reference"));
    builder.Connect(*thrust, channels->GetInputPort("thrust_produced"));
    const OutputPort* no_saturation = nullptr;
    if (!saturated) {
      no_saturation =
          &builder.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Zero(1), "ideal_actuators")
               ->get_output_port();
    }
    builder.Connect(saturated ? *saturated : *no_saturation,
                    channels->GetInputPort("rotor_saturated"));
    const OutputPort* calm = nullptr;
    if (!wind) {
      calm = &builder.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Zero(3), "calm_air")
                  ->get_output_port();
    }
    builder.Connect(wind ? *wind : *calm, channels->GetInputPort("wind"));
    const auto& labels = FlightLogChannels::ChannelLabels();
    loop.logger = builder.AddSystem<VectorLogSink>(static_cast<int>(labels.size()), s.log_period,
                                                   labels, "logger");
    builder.Connect(channels->get_output_port(), loop.logger->get_input_port());
  }
  loop.plant = plant;
  loop.position_controller = position;
  loop.mass_estimator = estimator;
  loop.diagram = builder.Build(s.name);
  return loop;
}

}  // namespace slung
