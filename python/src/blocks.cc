// The blocks from Python: the plant, controllers, estimators, sensors, actuators,
// disturbances, trajectories and primitives, with their parameter structs (fields settable
// by keyword: slung.HelixParameters(radius=2.0)).
#include <optional>
#include <string>
#include <vector>

#include "bindings.h"
#include "config/gain_schedule_yaml.h"
#include "systems/actuators/rotor_mixer.h"
#include "systems/baseline/input_shaper.h"
#include "systems/baseline/sliding_mode_control_law.h"
#include "systems/baseline/sliding_mode_controller.h"
#include "systems/baseline/sliding_mode_design.h"
#include "systems/controllers/disturbance_adaptive_position_controller.h"
#include "systems/controllers/geometric_attitude_controller.h"
#include "systems/controllers/knot_gain_schedule.h"
#include "systems/controllers/paper_gain_schedule.h"
#include "systems/controllers/parameter_adaptive_position_controller.h"
#include "systems/controllers/swing_reference.h"
#include "systems/disturbances/drag_disturbance.h"
#include "systems/disturbances/wind_model.h"
#include "systems/estimators/disturbance_estimator.h"
#include "systems/estimators/mass_estimator.h"
#include "systems/estimators/swing_kalman_filter.h"
#include "systems/plant/quadrotor_slung_load_plant.h"
#include "systems/primitives/adder.h"
#include "systems/primitives/constant_vector_source.h"
#include "systems/primitives/gain.h"
#include "systems/primitives/vector_log_sink.h"
#include "systems/primitives/zero_order_hold.h"
#include "systems/sensors/state_sensor.h"
#include "systems/trajectories/helix_trajectory.h"
#include "systems/trajectories/minimum_jerk_trajectory.h"
#include "systems/trajectories/set_point_trajectory.h"

namespace slung::python {
namespace {

#define SLUNG_FIELD(T, f) .def_readwrite(#f, &T::f)

void BindParameters(py::module_& m) {
  py::class_<SlungLoadParameters>(m, "SlungLoadParameters")
      .def(py::init<>()) SLUNG_FIELD(SlungLoadParameters, quadrotor_mass)
          SLUNG_FIELD(SlungLoadParameters, payload_mass)
              SLUNG_FIELD(SlungLoadParameters, cable_length)
                  SLUNG_FIELD(SlungLoadParameters, gravity)
                      SLUNG_FIELD(SlungLoadParameters, inertia_diagonal)
                          SLUNG_FIELD(SlungLoadParameters, cable_restitution);
  py::class_<ControllerModel>(m, "ControllerModel")
      .def(py::init<>()) SLUNG_FIELD(ControllerModel, quadrotor_mass)
          SLUNG_FIELD(ControllerModel, cable_length) SLUNG_FIELD(ControllerModel, gravity)
              SLUNG_FIELD(ControllerModel, heading);
  py::class_<PositionGains>(m, "PositionGains")
      .def(py::init<>()) SLUNG_FIELD(PositionGains, kpq) SLUNG_FIELD(PositionGains, kdq)
          SLUNG_FIELD(PositionGains, kpl) SLUNG_FIELD(PositionGains, kdl)
              SLUNG_FIELD(PositionGains, km);
  py::class_<AttitudeGains>(m, "AttitudeGains")
      .def(py::init<>()) SLUNG_FIELD(AttitudeGains, kr) SLUNG_FIELD(AttitudeGains, komega)
      .def_static("FromBandwidth", &AttitudeGains::FromBandwidth, py::arg("inertia_diagonal"),
                  py::arg("natural_frequency") = 30.0, py::arg("damping_ratio") = 0.9);
  using AttitudeOptions = GeometricAttitudeControllerOptions;
  py::class_<AttitudeOptions>(m, "GeometricAttitudeControllerOptions")
      .def(py::init<>()) SLUNG_FIELD(AttitudeOptions, inertia_diagonal)
          SLUNG_FIELD(AttitudeOptions, use_default_gains) SLUNG_FIELD(AttitudeOptions, gains)
              SLUNG_FIELD(AttitudeOptions, desired_rates_input);
  py::class_<MassEstimatorOptions>(m, "MassEstimatorOptions")
      .def(py::init<>()) SLUNG_FIELD(MassEstimatorOptions, initial_estimate)
          SLUNG_FIELD(MassEstimatorOptions, max_estimate)
              SLUNG_FIELD(MassEstimatorOptions, freeze_input);
  py::class_<DragParameters>(m, "DragParameters")
      .def(py::init<>()) SLUNG_FIELD(DragParameters, linear) SLUNG_FIELD(DragParameters, quadratic)
          SLUNG_FIELD(DragParameters, wind_input);
  py::class_<HelixParameters>(m, "HelixParameters")
      .def(py::init<>()) SLUNG_FIELD(HelixParameters, radius)
          SLUNG_FIELD(HelixParameters, angular_rate) SLUNG_FIELD(HelixParameters, climb_rate)
              SLUNG_FIELD(HelixParameters, center);
  py::class_<Waypoint>(m, "Waypoint")
      .def(py::init<>()) SLUNG_FIELD(Waypoint, time) SLUNG_FIELD(Waypoint, position);
  py::class_<DrydenParameters>(m, "DrydenParameters")
      .def(py::init<>()) SLUNG_FIELD(DrydenParameters, sigma)
          SLUNG_FIELD(DrydenParameters, scale_length) SLUNG_FIELD(DrydenParameters, airspeed)
              SLUNG_FIELD(DrydenParameters, sample_period) SLUNG_FIELD(DrydenParameters, seed);
  py::class_<Gust>(m, "Gust").def(py::init<>()) SLUNG_FIELD(Gust, start) SLUNG_FIELD(Gust, duration)
      SLUNG_FIELD(Gust, amplitude) SLUNG_FIELD(Gust, direction);
  py::class_<StateSensorParameters>(m, "StateSensorParameters")
      .def(py::init<>()) SLUNG_FIELD(StateSensorParameters, sample_period)
          SLUNG_FIELD(StateSensorParameters, position_std)
              SLUNG_FIELD(StateSensorParameters, velocity_std)
                  SLUNG_FIELD(StateSensorParameters, attitude_std)
                      SLUNG_FIELD(StateSensorParameters, angular_velocity_std)
                          SLUNG_FIELD(StateSensorParameters, swing_angle_std)
                              SLUNG_FIELD(StateSensorParameters, swing_rate_std)
                                  SLUNG_FIELD(StateSensorParameters, seed);
  py::class_<SwingKalmanFilterParameters>(m, "SwingKalmanFilterParameters")
      .def(py::init<>()) SLUNG_FIELD(SwingKalmanFilterParameters, cable_length)
          SLUNG_FIELD(SwingKalmanFilterParameters, gravity)
              SLUNG_FIELD(SwingKalmanFilterParameters, sample_period)
                  SLUNG_FIELD(SwingKalmanFilterParameters, angle_std)
                      SLUNG_FIELD(SwingKalmanFilterParameters, process_noise);
  py::class_<RotorConfiguration> rotors(m, "RotorConfiguration");
  py::enum_<RotorConfiguration::Frame>(rotors, "Frame")
      .value("kX", RotorConfiguration::Frame::kX)
      .value("kPlus", RotorConfiguration::Frame::kPlus);
  rotors.def(py::init<>()) SLUNG_FIELD(RotorConfiguration, frame)
      SLUNG_FIELD(RotorConfiguration, arm_length) SLUNG_FIELD(RotorConfiguration, yaw_coefficient)
          SLUNG_FIELD(RotorConfiguration, min_thrust) SLUNG_FIELD(RotorConfiguration, max_thrust)
              SLUNG_FIELD(RotorConfiguration, time_constant);
}

void BindSchedules(py::module_& m) {
  py::class_<GainSchedule>(m, "GainSchedule")
      .def("Evaluate", &GainSchedule::Evaluate, py::arg("payload_mass"))
      .def("description", &GainSchedule::description);
  py::class_<PaperGainSchedule, GainSchedule>(m, "PaperGainSchedule").def(py::init<>());
  py::class_<KnotGainSchedule, GainSchedule>(m, "KnotGainSchedule");
  m.def("LoadGainSchedule", &LoadGainSchedule, py::arg("path"),
        "A gain-schedule YAML file (docs/design.md); raises ConfigError for bad input.");
}

void BindPlantAndControllers(py::module_& m) {
  using Plant = QuadrotorSlungLoadPlant;
  py::class_<Plant, LeafSystem>(m, "QuadrotorSlungLoadPlant", py::dynamic_attr())
      .def(py::init<const SlungLoadParameters&, const std::optional<Eigen::VectorXd>&,
                    std::string>(),
           py::arg("parameters") = SlungLoadParameters{}, py::arg("initial_state") = py::none(),
           py::arg("name") = "plant")
      .def_static(
          "MakeState",
          [](const Eigen::Vector3d& position, double alpha, double beta, double alpha_dot,
             double beta_dot) {
            return Plant::MakeState(position, alpha, beta, alpha_dot, beta_dot);
          },
          py::arg("position"), py::arg("alpha") = 0.0, py::arg("beta") = 0.0,
          py::arg("alpha_dot") = 0.0, py::arg("beta_dot") = 0.0)
      .def("SetPayloadMass", &Plant::SetPayloadMass, py::arg("context"), py::arg("mass"));
  py::class_<ParameterAdaptivePositionController, LeafSystem>(
      m, "ParameterAdaptivePositionController", py::dynamic_attr())
      .def(py::init<const ControllerModel&, const GainSchedule&, std::string>(), py::arg("model"),
           py::arg("schedule"), py::arg("name") = "position_controller");
  py::class_<GeometricAttitudeController, LeafSystem>(m, "GeometricAttitudeController",
                                                      py::dynamic_attr())
      .def(py::init<const GeometricAttitudeControllerOptions&, std::string>(),
           py::arg("options") = GeometricAttitudeControllerOptions{},
           py::arg("name") = "attitude_controller");
  py::class_<MassEstimator, LeafSystem>(m, "MassEstimator", py::dynamic_attr())
      .def(py::init<const GainSchedule&, const MassEstimatorOptions&, std::string>(),
           py::arg("schedule"), py::arg("options") = MassEstimatorOptions{},
           py::arg("name") = "mass_estimator");
  py::class_<SwingKalmanFilter, LeafSystem>(m, "SwingKalmanFilter", py::dynamic_attr())
      .def(py::init<const SwingKalmanFilterParameters&, const std::optional<Eigen::VectorXd>&,
                    std::string>(),
           py::arg("parameters"), py::arg("initial_state") = py::none(),
           py::arg("name") = "swing_filter");
  py::class_<StateSensor, LeafSystem>(m, "StateSensor", py::dynamic_attr())
      .def(py::init<const StateSensorParameters&, const std::optional<Eigen::VectorXd>&,
                    std::string>(),
           py::arg("parameters"), py::arg("initial_value") = py::none(),
           py::arg("name") = "state_sensor");
  py::class_<RotorMixer, LeafSystem>(m, "RotorMixer", py::dynamic_attr())
      .def(py::init<const RotorConfiguration&, std::string>(), py::arg("configuration"),
           py::arg("name") = "rotors");
  py::class_<DragDisturbance, LeafSystem>(m, "DragDisturbance", py::dynamic_attr())
      .def(py::init<const DragParameters&, std::string>(), py::arg("parameters") = DragParameters{},
           py::arg("name") = "drag");
  py::class_<WindModel, LeafSystem>(m, "WindModel", py::dynamic_attr())
      .def(py::init<const Eigen::Vector3d&, const DrydenParameters&, std::vector<Gust>,
                    std::string>(),
           py::arg("mean_wind"), py::arg("dryden") = DrydenParameters{},
           py::arg("gusts") = std::vector<Gust>{}, py::arg("name") = "wind");
}

// The disturbance-adaptive controller and its estimator (docs/disturbance.md).
void BindDisturbanceAdaptive(py::module_& m) {
  py::enum_<SwingReference>(m, "SwingReference")
      .value("kZero", SwingReference::kZero)
      .value("kAcceleration", SwingReference::kAcceleration);
  m.def("EquilibriumSwing", &EquilibriumSwing, py::arg("acceleration"), py::arg("gravity"),
        "The swing (alpha_d, beta_d) at which a payload accelerating with `acceleration` hangs "
        "still (docs/disturbance.md §10).");
  py::class_<DisturbanceCompensation>(m, "DisturbanceCompensation")
      .def(py::init<>()) SLUNG_FIELD(DisturbanceCompensation, drag_compensation)
          SLUNG_FIELD(DisturbanceCompensation, drag)
              SLUNG_FIELD(DisturbanceCompensation, swing_reference);
  using Estimator = DisturbanceEstimatorParameters;
  py::class_<Estimator>(m, "DisturbanceEstimatorParameters")
      .def(py::init<>()) SLUNG_FIELD(Estimator, rate) SLUNG_FIELD(Estimator, leakage)
          SLUNG_FIELD(Estimator, max_acceleration) SLUNG_FIELD(Estimator, freeze_input)
              SLUNG_FIELD(Estimator, cable_taut_input);
  py::class_<DisturbanceEstimator, LeafSystem>(m, "DisturbanceEstimator", py::dynamic_attr())
      .def(py::init<const Estimator&, std::string>(), py::arg("parameters") = Estimator{},
           py::arg("name") = "disturbance_estimator");
  py::class_<DisturbanceAdaptivePositionController, LeafSystem>(
      m, "DisturbanceAdaptivePositionController", py::dynamic_attr())
      .def(py::init<const ControllerModel&, const GainSchedule&, const DisturbanceCompensation&,
                    std::string>(),
           py::arg("model"), py::arg("schedule"),
           py::arg("compensation") = DisturbanceCompensation{},
           py::arg("name") = "position_controller");
}

void BindTrajectoriesAndPrimitives(py::module_& m) {
  py::class_<Trajectory, LeafSystem>(m, "Trajectory", py::dynamic_attr());
  py::class_<SetPointTrajectory, Trajectory>(m, "SetPointTrajectory")
      .def(py::init<const Eigen::Vector3d&, std::string>(), py::arg("position"),
           py::arg("name") = "trajectory");
  py::class_<HelixTrajectory, Trajectory>(m, "HelixTrajectory")
      .def(py::init<const HelixParameters&, std::string>(),
           py::arg("parameters") = HelixParameters{}, py::arg("name") = "trajectory");
  py::class_<MinimumJerkTrajectory, Trajectory>(m, "MinimumJerkTrajectory")
      .def(py::init<std::vector<Waypoint>, std::string>(), py::arg("waypoints"),
           py::arg("name") = "trajectory");
  py::class_<ConstantVectorSource, LeafSystem>(m, "ConstantVectorSource", py::dynamic_attr())
      .def(py::init<const Eigen::VectorXd&, std::string>(), py::arg("value"),
           py::arg("name") = "constant");
  py::class_<Gain, LeafSystem>(m, "Gain", py::dynamic_attr())
      .def(py::init<const Eigen::MatrixXd&, std::string>(), py::arg("k"), py::arg("name") = "gain")
      .def(py::init<double, int, std::string>(), py::arg("k"), py::arg("size"),
           py::arg("name") = "gain");
  py::class_<Adder, LeafSystem>(m, "Adder", py::dynamic_attr())
      .def(py::init<int, int, std::string>(), py::arg("num_inputs"), py::arg("size"),
           py::arg("name") = "adder");
  py::class_<ZeroOrderHold, LeafSystem>(m, "ZeroOrderHold", py::dynamic_attr())
      .def(py::init<double, int, std::string>(), py::arg("period"), py::arg("size"),
           py::arg("name") = "zoh")
      .def(py::init<double, const Eigen::VectorXd&, std::string>(), py::arg("period"),
           py::arg("initial_value"), py::arg("name") = "zoh");
  py::class_<VectorLogSink, LeafSystem>(m, "VectorLogSink", py::dynamic_attr())
      .def(py::init<int, double, std::vector<std::string>, std::string>(), py::arg("size"),
           py::arg("period"), py::arg("labels") = std::vector<std::string>{},
           py::arg("name") = "logger")
      .def(
          "FindLog",
          [](const VectorLogSink& sink, const Context& root) {
            // A copy: the recording keeps growing while the simulation runs.
            const TimeSeries& log = sink.FindLog(root);
            py::dict out;
            Eigen::VectorXd t = Eigen::Map<const Eigen::VectorXd>(log.times().data(), log.size());
            out["t"] = t;
            for (int c = 0; c < log.width(); ++c) {
              py::str label =
                  log.labels().empty() ? py::str("c{}").format(c) : py::str(log.labels()[c]);
              out[label] = log.Column(c);
            }
            return out;
          },
          py::arg("root_context"));
}

// The paper's baseline: the sliding-mode law, its block and its pole-placement design, and
// the input shaper that shapes its reference (docs/baseline.md).
void BindBaseline(py::module_& m) {
  py::class_<SlidingModeGains>(m, "SlidingModeGains")
      .def(py::init<>()) SLUNG_FIELD(SlidingModeGains, lambda_horizontal)
          SLUNG_FIELD(SlidingModeGains, swing_rate) SLUNG_FIELD(SlidingModeGains, swing_angle)
              SLUNG_FIELD(SlidingModeGains, lambda_vertical)
                  SLUNG_FIELD(SlidingModeGains, switching_gain)
                      SLUNG_FIELD(SlidingModeGains, boundary_layer);
  py::class_<SlidingModeDesign>(m, "SlidingModeDesign")
      .def(py::init<>()) SLUNG_FIELD(SlidingModeDesign, position_bandwidth)
          SLUNG_FIELD(SlidingModeDesign, swing_frequency)
              SLUNG_FIELD(SlidingModeDesign, swing_damping)
                  SLUNG_FIELD(SlidingModeDesign, horizontal_reaching_rate)
                      SLUNG_FIELD(SlidingModeDesign, vertical_bandwidth)
                          SLUNG_FIELD(SlidingModeDesign, vertical_reaching_rate)
                              SLUNG_FIELD(SlidingModeDesign, switching_gain);
  m.def("DesignSlidingModeGains", &DesignSlidingModeGains, py::arg("design"),
        py::arg("cable_length") = 1.0, py::arg("gravity") = 9.81);
  m.def("MatchVarParamAtHover", &MatchVarParamAtHover, py::arg("gains"),
        py::arg("cable_length") = 1.0, py::arg("gravity") = 9.81,
        py::arg("switching_gain") = Eigen::Vector3d(1.0, 1.0, 5.0));
  m.def("VarParamHorizontalPolynomial", &VarParamHorizontalPolynomial, py::arg("gains"),
        py::arg("cable_length") = 1.0, py::arg("gravity") = 9.81);
  m.def("SmcHorizontalPolynomial", &SmcHorizontalPolynomial, py::arg("design"));

  py::class_<PositionControlOutput>(m, "PositionControlOutput")
      .def_readonly("thrust", &PositionControlOutput::thrust)
      .def_readonly("desired_attitude", &PositionControlOutput::desired_attitude)
      .def_readonly("force", &PositionControlOutput::force)
      .def_readonly("u_q", &PositionControlOutput::u_q)
      .def_readonly("swing", &PositionControlOutput::swing)
      .def_readonly("surface", &PositionControlOutput::surface);
  py::class_<SlidingModeControlLaw>(m, "SlidingModeControlLaw")
      .def(py::init<const ControllerModel&, const SlidingModeGains&>(), py::arg("model"),
           py::arg("gains"))
      .def(
          "Compute",
          [](const SlidingModeControlLaw& law, const PositionControlLaw::StateVector& state,
             const Eigen::Matrix<double, 9, 1>& reference, double mass_estimate) {
            const ReferenceSample r{reference.head<3>(), reference.segment<3>(3),
                                    reference.tail<3>()};
            PositionControlOutput out;
            law.Compute(state, r, mass_estimate, &out);
            return out;
          },
          py::arg("state"), py::arg("reference"), py::arg("mass_estimate"),
          "The law at a plant state (19) and reference (9: p_d, v_d, a_d, as a Trajectory's "
          "output) with the mass estimate m_hat (kg).")
      .def("gains", &SlidingModeControlLaw::gains);
  py::class_<SlidingModeController, LeafSystem>(m, "SlidingModeController", py::dynamic_attr())
      .def(py::init<const ControllerModel&, const SlidingModeGains&, std::string>(),
           py::arg("model"), py::arg("gains"), py::arg("name") = "position_controller")
      .def("gains", &SlidingModeController::gains);

  py::class_<ShaperImpulses>(m, "ShaperImpulses")
      .def(py::init<>()) SLUNG_FIELD(ShaperImpulses, amplitudes) SLUNG_FIELD(ShaperImpulses, times);
  m.def("DesignZvShaper", &DesignZvShaper, py::arg("omega"), py::arg("zeta"));
  m.def("DesignZvdShaper", &DesignZvdShaper, py::arg("omega"), py::arg("zeta"));
  m.def("DesignZvddShaper", &DesignZvddShaper, py::arg("omega"), py::arg("zeta"));
  m.def("ResidualVibration", &ResidualVibration, py::arg("impulses"), py::arg("omega"),
        py::arg("zeta"));
  m.def("SuggestShaperSamplePeriod", &SuggestShaperSamplePeriod, py::arg("impulses"),
        py::arg("max_period"));
  py::class_<InputShaper, LeafSystem>(m, "InputShaper", py::dynamic_attr())
      .def(py::init([](int size, const ShaperImpulses& impulses, double sample_period,
                       const std::optional<Eigen::VectorXd>& initial_input, double start_time,
                       std::string name) {
             return std::make_unique<InputShaper>(size, impulses, sample_period,
                                                  initial_input.value_or(Eigen::VectorXd()),
                                                  start_time, std::move(name));
           }),
           py::arg("size"), py::arg("impulses"), py::arg("sample_period"),
           py::arg("initial_input") = py::none(), py::arg("start_time") = 0.0,
           py::arg("name") = "input_shaper")
      .def("impulses", &InputShaper::impulses)
      .def("sample_period", &InputShaper::sample_period)
      .def("history_length", &InputShaper::history_length)
      .def("SetInitialInput", &InputShaper::SetInitialInput, py::arg("context"), py::arg("value"));
}

}  // namespace

void BindBlocks(py::module_& m) {
  BindParameters(m);
  BindSchedules(m);
  BindPlantAndControllers(m);
  BindTrajectoriesAndPrimitives(m);
  BindBaseline(m);
  BindDisturbanceAdaptive(m);
}

}  // namespace slung::python
