#include "closed_loop/closed_loop.h"

#include <algorithm>
#include <stdexcept>

#include "closed_loop/flight_log_channels.h"
#include "closed_loop/metric_log_channels.h"
#include "config/smc_setup.h"
#include "systems/actuators/rotor_mixer.h"
#include "systems/baseline/input_shaper.h"
#include "systems/baseline/sliding_mode_controller.h"
#include "systems/controllers/disturbance_adaptive_position_controller.h"
#include "systems/controllers/geometric_attitude_controller.h"
#include "systems/controllers/parameter_adaptive_position_controller.h"
#include "systems/disturbances/drag_disturbance.h"
#include "systems/disturbances/wind_model.h"
#include "systems/estimators/disturbance_estimator.h"
#include "systems/estimators/mass_estimator.h"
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
  if (s.payload_on_ground) {
    return QuadrotorSlungLoadPlant::MakeGroundState(
        s.initial_position, s.initial_velocity, s.vehicle.cable_length, s.vehicle.ground_height);
  }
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

// The blocks and ports wired so far, handed from one assembly step to the next. The steps add
// systems in a fixed order: it decides the layout of the diagram's state vector.
struct Wiring {
  explicit Wiring(const Scenario& scenario) : s(scenario) {}
  const Scenario& s;
  DiagramBuilder builder;
  QuadrotorSlungLoadPlant* plant = nullptr;
  Trajectory* trajectory = nullptr;
  PositionController* position = nullptr;
  const OutputPort* reference_for_controller = nullptr;  // the task, or its shaped version
  MassEstimator* estimator = nullptr;
  DisturbanceEstimator* disturbance_estimator = nullptr;  // disturbance_adaptive only
  bool freeze_estimator = false;
  GeometricAttitudeController* attitude = nullptr;
  const OutputPort* wind = nullptr;  // null in calm air
  const OutputPort* quadrotor_force = nullptr;
  const OutputPort* payload_force = nullptr;
  const OutputPort* measured_state = nullptr;  // what the position controller reads
  const OutputPort* attitude_state = nullptr;  // what the attitude controller reads
  const OutputPort* commanded_thrust = nullptr;
  const OutputPort* commanded_torque = nullptr;
  const OutputPort* thrust = nullptr;  // what reaches the plant
  const OutputPort* torque = nullptr;
  const OutputPort* saturated = nullptr;  // null with ideal actuators
  const LeafSystem* rotors = nullptr;
  const OutputPort* freeze = nullptr;  // the sampled saturation flag, when it holds m̂
};

void AddPlantAndReference(Wiring* w) {
  w->plant = w->builder.AddSystem<QuadrotorSlungLoadPlant>(w->s.vehicle, InitialPlantState(w->s),
                                                           "plant", w->s.payload_on_ground);
  w->trajectory = w->builder.AddSystem(MakeTrajectory(w->s.trajectory));
  w->reference_for_controller = &w->trajectory->get_output_port();
  w->measured_state = &w->plant->state_output();
  w->attitude_state = &w->plant->state_output();
}

// The paper's var-param law, or the SMC baseline reading the shaped reference (the logged
// reference stays the unshaped task, so errors are measured against what was asked for).
void AddPositionController(Wiring* w) {
  const Scenario& s = w->s;
  ControllerModel model;
  model.quadrotor_mass = s.vehicle.quadrotor_mass;
  model.cable_length = s.vehicle.cable_length;
  model.gravity = s.vehicle.gravity;
  model.heading = s.heading;
  if (s.controller == ControllerType::kSmc) {
    w->position = w->builder.AddSystem<SlidingModeController>(model, ResolveSmcGains(s));
    const ResolvedShaper shaper = ResolveSmcShaper(s);
    // Before t = 0 the reference is taken to be the initial state at rest, so a set point
    // away from p_0 is a step the shaper splits up.
    Eigen::VectorXd initial_reference = Eigen::VectorXd::Zero(Trajectory::kSize);
    initial_reference.segment<3>(Trajectory::kPosition) = s.initial_position;
    initial_reference.segment<3>(Trajectory::kVelocity) = s.initial_velocity;
    auto* input_shaper =
        w->builder.AddSystem<InputShaper>(Trajectory::kSize, shaper.impulses, shaper.sample_period,
                                          initial_reference, 0.0, "reference_shaper");
    w->builder.Connect(w->trajectory->get_output_port(), input_shaper->GetInputPort("u"));
    w->reference_for_controller = &input_shaper->GetOutputPort("y");
  } else if (s.controller == ControllerType::kDisturbanceAdaptive) {
    DisturbanceCompensation compensation;
    compensation.drag_compensation = s.drag_compensation;
    compensation.swing_reference = s.swing_reference;
    compensation.drag.linear = s.drag_mu1;
    compensation.drag.quadratic = s.drag_mu2;
    w->position = w->builder.AddSystem<DisturbanceAdaptivePositionController>(
        model, *s.gain_schedule, compensation);
  } else {
    w->position =
        w->builder.AddSystem<ParameterAdaptivePositionController>(model, *s.gain_schedule);
  }
  w->thrust = &w->position->GetOutputPort("thrust");
}

void AddEstimatorAndAttitude(Wiring* w) {
  const Scenario& s = w->s;
  // The disturbance-adaptive controller holds both estimates while the rotors saturate (whatever
  // rotors.freeze_estimator_when_saturated says) and while the cable is slack (whatever
  // controller.hold_estimate_when_slack says).
  const bool adaptive = s.controller == ControllerType::kDisturbanceAdaptive;
  w->freeze_estimator = s.rotors.enabled && (s.rotors.freeze_estimator_when_saturated || adaptive);
  const bool hold_when_slack = s.hold_estimate_when_slack || adaptive;
  MassEstimatorOptions estimator_options;
  estimator_options.initial_estimate = s.initial_mass_estimate;
  estimator_options.max_estimate = s.max_mass_estimate;
  estimator_options.freeze_input = w->freeze_estimator;
  estimator_options.cable_taut_input = hold_when_slack;
  w->estimator = w->builder.AddSystem<MassEstimator>(*s.gain_schedule, estimator_options);
  if (adaptive) {
    DisturbanceEstimatorParameters parameters = s.disturbance_estimator;
    parameters.freeze_input = w->freeze_estimator;
    parameters.cable_taut_input = true;
    w->disturbance_estimator = w->builder.AddSystem<DisturbanceEstimator>(parameters);
  }
  if (hold_when_slack) {
    // The load cell's "cable taut" flag: sampled with the sensors in a sampled loop; in the
    // continuous loop read as it is (it changes only at the plant's events, so unlike the
    // saturation flag it cannot chatter; docs/real-conditions.md).
    const OutputPort* taut = &w->plant->cable_taut_output();
    if (s.measurement.enabled) {
      auto* check = w->builder.AddSystem<ZeroOrderHold>(
          s.measurement.sensor.sample_period,
          Eigen::VectorXd::Constant(1, s.payload_on_ground ? 0.0 : 1.0), "taut_check");
      w->builder.Connect(*taut, check->GetInputPort("u"));
      taut = &check->GetOutputPort("y");
    }
    w->builder.Connect(*taut, w->estimator->GetInputPort("cable_taut"));
    if (w->disturbance_estimator != nullptr) {
      w->builder.Connect(*taut, w->disturbance_estimator->GetInputPort("cable_taut"));
    }
  }

  GeometricAttitudeControllerOptions attitude_options;
  attitude_options.inertia_diagonal = s.vehicle.inertia_diagonal;
  attitude_options.use_default_gains = false;
  attitude_options.gains = AttitudeGains::FromBandwidth(
      s.vehicle.inertia_diagonal, s.attitude_natural_frequency, s.attitude_damping_ratio);
  w->attitude = w->builder.AddSystem<GeometricAttitudeController>(attitude_options);
  w->torque = &w->attitude->GetOutputPort("torque");
}

// Wind reaches the vehicle (and optionally the payload) through the drag law.
void AddDisturbances(Wiring* w) {
  const Scenario& s = w->s;
  DiagramBuilder& builder = w->builder;
  if (s.wind.enabled) {
    DrydenParameters dryden = s.wind.dryden;
    dryden.seed = s.seed;
    w->wind = &builder.AddSystem<WindModel>(s.wind.mean, dryden, s.wind.gusts, "wind")
                   ->GetOutputPort("wind");
  }
  if (s.drag_enabled) {
    DragParameters drag;
    drag.linear = s.drag_mu1;
    drag.quadratic = s.drag_mu2;
    drag.wind_input = w->wind != nullptr;
    auto* disturbance = builder.AddSystem<DragDisturbance>(drag);
    builder.Connect(w->plant->state_output(), disturbance->GetInputPort("state"));
    if (w->wind) builder.Connect(*w->wind, disturbance->GetInputPort("wind"));
    w->quadrotor_force = &disturbance->GetOutputPort("force");
  } else {
    w->quadrotor_force =
        &builder.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Zero(3), "no_drag")
             ->get_output_port();
  }
  if (s.wind.enabled && s.wind.payload_drag) {
    DragParameters drag;
    drag.linear = s.wind.payload_mu1;
    drag.quadratic = s.wind.payload_mu2;
    drag.wind_input = true;
    drag.on_payload = true;
    auto* disturbance = builder.AddSystem<DragDisturbance>(drag, "payload_drag");
    builder.Connect(w->plant->payload_output(), disturbance->GetInputPort("payload"));
    builder.Connect(*w->wind, disturbance->GetInputPort("wind"));
    w->payload_force = &disturbance->GetOutputPort("force");
  } else {
    w->payload_force =
        &builder.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Zero(3), "payload_force")
             ->get_output_port();
  }
}

// What the controllers see: the true state, or a sampled noisy measurement (with the swing
// from a Kalman filter); and what they command: continuous, or sampled and held. The attitude
// loop reads only q and Ω: it takes them straight from the sensor, a period fresher than the
// filter's pass-through (docs/measurement.md §4).
void AddMeasurement(Wiring* w) {
  const Scenario& s = w->s;
  DiagramBuilder& builder = w->builder;
  if (s.measurement.enabled) {
    const MeasurementSpec& m = s.measurement;
    StateSensorParameters sensor_parameters = m.sensor;
    sensor_parameters.seed = s.seed;
    auto* sensor = builder.AddSystem<StateSensor>(sensor_parameters, InitialPlantState(s));
    builder.Connect(w->plant->state_output(), sensor->state_input());
    w->measured_state = &sensor->measured_state_output();
    w->attitude_state = w->measured_state;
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
      builder.Connect(*w->measured_state, swing_filter->measured_state_input());
      builder.Connect(w->plant->acceleration_output(), swing_filter->acceleration_input());
      w->measured_state = &swing_filter->state_output();
    }
    if (m.hold_controls) {
      auto* thrust_hold =
          builder.AddSystem<ZeroOrderHold>(m.sensor.sample_period, 1, "thrust_hold");
      auto* torque_hold =
          builder.AddSystem<ZeroOrderHold>(m.sensor.sample_period, 3, "torque_hold");
      builder.Connect(*w->thrust, thrust_hold->GetInputPort("u"));
      builder.Connect(*w->torque, torque_hold->GetInputPort("u"));
      w->thrust = &thrust_hold->GetOutputPort("y");
      w->torque = &torque_hold->GetOutputPort("y");
    }
  }
  w->commanded_thrust = w->thrust;
  w->commanded_torque = w->torque;
}

// What reaches the plant: the commanded wrench, or what the rotors make of it.
void AddActuators(Wiring* w) {
  const Scenario& s = w->s;
  if (!s.rotors.enabled) return;
  DiagramBuilder& builder = w->builder;
  // The lagged rotors start at what the controller asks for at rest: its hover thrust
  // (m_q + m̂(0)) g shared by four, within the limits.
  RotorConfiguration configuration = s.rotors.configuration;
  configuration.initial_thrust =
      std::clamp((s.vehicle.quadrotor_mass + s.initial_mass_estimate) * s.vehicle.gravity / 4.0,
                 configuration.min_thrust, configuration.max_thrust);
  auto* rotors = builder.AddSystem<RotorMixer>(configuration, "rotors");
  builder.Connect(*w->thrust, rotors->GetInputPort("thrust"));
  builder.Connect(*w->torque, rotors->GetInputPort("torque"));
  w->thrust = &rotors->GetOutputPort("thrust");
  w->torque = &rotors->GetOutputPort("torque");
  w->saturated = &rotors->GetOutputPort("saturated");
  if (w->freeze_estimator) {
    // The flight computer checks saturation once per control period: a continuous freeze
    // switch would chatter on the saturation boundary (Filippov sliding) and stall CVODE.
    const double period =
        s.measurement.enabled ? s.measurement.sensor.sample_period : kSaturationCheckPeriod;
    auto* check = builder.AddSystem<ZeroOrderHold>(period, 1, "saturation_check");
    builder.Connect(*w->saturated, check->GetInputPort("u"));
    w->freeze = &check->GetOutputPort("y");
  }
  w->rotors = rotors;
}

// The sampled saturation flag holds the estimates while a rotor is at its limit (the cable's
// hold is wired with the estimators).
void ConnectEstimatorFreeze(Wiring* w) {
  if (w->freeze == nullptr) return;
  w->builder.Connect(*w->freeze, w->estimator->GetInputPort("freeze"));
  if (w->disturbance_estimator != nullptr) {
    w->builder.Connect(*w->freeze, w->disturbance_estimator->GetInputPort("freeze"));
  }
}

void ConnectControllersAndPlant(Wiring* w) {
  DiagramBuilder& builder = w->builder;
  PositionController* position = w->position;
  builder.Connect(*w->measured_state, position->GetInputPort("state"));
  builder.Connect(*w->reference_for_controller, position->GetInputPort("reference"));
  builder.Connect(w->estimator->GetOutputPort("mass_estimate"),
                  position->GetInputPort("mass_estimate"));
  builder.Connect(position->GetOutputPort("u_q"), w->estimator->GetInputPort("u_q"));
  if (w->disturbance_estimator != nullptr) {
    builder.Connect(w->disturbance_estimator->GetOutputPort("disturbance_estimate"),
                    position->GetInputPort("disturbance_estimate"));
    builder.Connect(position->GetOutputPort("u_q"), w->disturbance_estimator->GetInputPort("u_q"));
  }
  builder.Connect(*w->attitude_state, w->attitude->GetInputPort("state"));
  builder.Connect(position->GetOutputPort("desired_attitude"),
                  w->attitude->GetInputPort("desired_attitude"));
  builder.Connect(*w->thrust, w->plant->thrust_input());
  builder.Connect(*w->torque, w->plant->torque_input());
  builder.Connect(*w->quadrotor_force, w->plant->force_quadrotor_input());
  builder.Connect(*w->payload_force, w->plant->force_payload_input());
}

// The trajectory.csv channels, recorded every scenario.log_period seconds.
const VectorLogSink* AddLogging(Wiring* w) {
  DiagramBuilder& builder = w->builder;
  const QuadrotorSlungLoadPlant& plant = *w->plant;
  const bool adaptive = w->disturbance_estimator != nullptr;
  auto* channels = builder.AddSystem<FlightLogChannels>(adaptive);
  builder.Connect(plant.state_output(), channels->GetInputPort("state"));
  builder.Connect(plant.swing_output(), channels->GetInputPort("swing"));
  builder.Connect(plant.payload_output(), channels->GetInputPort("payload"));
  builder.Connect(plant.tension_output(), channels->GetInputPort("tension"));
  builder.Connect(plant.mode_output(), channels->GetInputPort("mode"));
  builder.Connect(*w->commanded_thrust, channels->GetInputPort("thrust"));
  builder.Connect(*w->commanded_torque, channels->GetInputPort("torque"));
  builder.Connect(*w->measured_state, channels->GetInputPort("measured_state"));
  builder.Connect(*w->quadrotor_force, channels->GetInputPort("force_quadrotor"));
  builder.Connect(w->estimator->GetOutputPort("mass_estimate"),
                  channels->GetInputPort("mass_estimate"));
  builder.Connect(w->trajectory->get_output_port(), channels->GetInputPort("reference"));
  builder.Connect(*w->thrust, channels->GetInputPort("thrust_produced"));
  const OutputPort* saturated = w->saturated;
  if (!saturated) {
    saturated =
        &builder.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Zero(1), "ideal_actuators")
             ->get_output_port();
  }
  builder.Connect(*saturated, channels->GetInputPort("rotor_saturated"));
  const OutputPort* wind = w->wind;
  if (!wind) {
    wind = &builder.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Zero(3), "calm_air")
                ->get_output_port();
  }
  builder.Connect(*wind, channels->GetInputPort("wind"));
  if (adaptive) {
    builder.Connect(w->disturbance_estimator->GetOutputPort("disturbance_estimate"),
                    channels->GetInputPort("disturbance_estimate"));
  }
  const auto& labels = FlightLogChannels::ChannelLabels(adaptive);
  auto* logger = builder.AddSystem<VectorLogSink>(static_cast<int>(labels.size()), w->s.log_period,
                                                  labels, "logger");
  builder.Connect(channels->get_output_port(), logger->get_input_port());
  return logger;
}

// The channels ComputeRunMetrics reads, recorded every scenario.log_period seconds.
const VectorLogSink* AddMetricLogging(Wiring* w) {
  DiagramBuilder& builder = w->builder;
  auto* channels = builder.AddSystem<MetricLogChannels>();
  builder.Connect(w->plant->state_output(), channels->GetInputPort("state"));
  builder.Connect(w->plant->swing_output(), channels->GetInputPort("swing"));
  builder.Connect(*w->commanded_thrust, channels->GetInputPort("thrust"));
  builder.Connect(w->estimator->GetOutputPort("mass_estimate"),
                  channels->GetInputPort("mass_estimate"));
  builder.Connect(w->trajectory->get_output_port(), channels->GetInputPort("reference"));
  const auto& labels = MetricLogChannels::ChannelLabels();
  auto* logger = builder.AddSystem<VectorLogSink>(static_cast<int>(labels.size()), w->s.log_period,
                                                  labels, "logger");
  builder.Connect(channels->get_output_port(), logger->get_input_port());
  return logger;
}

}  // namespace

ClosedLoop BuildClosedLoop(const Scenario& s, bool log) {
  return BuildClosedLoop(s, log ? FlightLog::kFull : FlightLog::kNone);
}

ClosedLoop BuildClosedLoop(const Scenario& s, FlightLog log) {
  if (!s.gain_schedule) throw std::invalid_argument("BuildClosedLoop: scenario has no schedule");
  Wiring w(s);
  AddPlantAndReference(&w);
  AddPositionController(&w);
  AddEstimatorAndAttitude(&w);
  AddDisturbances(&w);
  AddMeasurement(&w);
  AddActuators(&w);
  ConnectEstimatorFreeze(&w);
  ConnectControllersAndPlant(&w);
  ClosedLoop loop;
  if (log == FlightLog::kFull) loop.logger = AddLogging(&w);
  if (log == FlightLog::kMetrics) loop.logger = AddMetricLogging(&w);
  loop.plant = w.plant;
  loop.position_controller = w.position;
  loop.mass_estimator = w.estimator;
  loop.rotors = w.rotors;
  loop.disturbance_estimator = w.disturbance_estimator;
  loop.diagram = w.builder.Build(s.name);
  return loop;
}

}  // namespace slung
