// The disturbance-adaptive controller (docs/disturbance.md): its estimator and law as pure
// functions, the closed loop's equilibrium under a constant force (analytic), identifiability
// of a vertical force against a mass error, anti-windup, the keys, and the augmented linear
// loop against the numerical linearisation of the simulated diagram.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "closed_loop/closed_loop.h"
#include "config/config_error.h"
#include "config/scenario.h"
#include "slung_source_paths.h"
#include "stability/disturbance_closed_loop.h"
#include "systems/controllers/disturbance_adaptive_control_law.h"
#include "systems/controllers/paper_gain_schedule.h"
#include "systems/controllers/swing_reference.h"
#include "systems/estimators/disturbance_estimator.h"
#include "systems/plant/slung_load_dynamics.h"
#include "systems/simulation/simulator.h"
#include "tests/common/allocation_counter.h"

namespace slung {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

TEST(DisturbanceEstimatorTest, RateLawBoundAndHold) {
  DisturbanceEstimatorParameters p;
  p.rate = Eigen::Vector3d(1.0, 2.0, 3.0);
  p.leakage = Eigen::Vector3d(0.0, 0.5, 1.0);
  p.max_acceleration = 2.0;
  const DisturbanceEstimator e(p);
  const Eigen::Vector3d u(0.4, -0.2, 0.1);
  const Eigen::Vector3d d(0.3, 0.6, -1.0);
  const Eigen::Vector3d r = e.EstimateRate(d, u, false);
  EXPECT_DOUBLE_EQ(r.x(), -1.0 * 0.4);
  EXPECT_DOUBLE_EQ(r.y(), -2.0 * -0.2 - 0.5 * 0.6);
  EXPECT_DOUBLE_EQ(r.z(), -3.0 * 0.1 - 1.0 * -1.0);
  EXPECT_EQ(e.EstimateRate(d, u, true), Eigen::Vector3d::Zero());
  // At the bound an outward rate is cut, an inward one kept.
  const Eigen::Vector3d at_bound(2.0, -2.0, 0.0);
  const Eigen::Vector3d r2 = e.EstimateRate(at_bound, Eigen::Vector3d(-1.0, 1.0, 0.0), false);
  EXPECT_EQ(r2.x(), 0.0);
  EXPECT_EQ(r2.y(), 0.0);
  // An inward rate at the bound is kept.
  EXPECT_LT(e.EstimateRate(at_bound, Eigen::Vector3d(1.0, 0.0, 0.0), false).x(), 0.0);
  // A vertical rate without leakage would leave the vertical force / mass direction neutral.
  p.leakage.z() = 0.0;
  EXPECT_THROW(DisturbanceEstimator{p}, std::invalid_argument);
  p.leakage.z() = 1.0;
  p.rate.x() = -1.0;
  EXPECT_THROW(DisturbanceEstimator{p}, std::invalid_argument);
}

TEST(DisturbanceEstimatorTest, SaturationAndASlackCableEachHoldTheEstimate) {
  DisturbanceEstimatorParameters p;
  p.freeze_input = true;
  p.cable_taut_input = true;
  const DisturbanceEstimator e(p);
  auto context = e.CreateDefaultContext();
  const Eigen::Vector3d u(0.4, -0.2, 0.1);
  e.GetInputPort("u_q").FixValue(context.get(), u);
  Eigen::VectorXd rate(3);
  // Each of the four flag combinations: only "not saturated and taut" adapts.
  for (const double freeze : {0.0, 1.0}) {
    for (const double taut : {0.0, 1.0}) {
      e.GetInputPort("freeze").FixValue(context.get(), freeze);
      e.GetInputPort("cable_taut").FixValue(context.get(), taut);
      e.CalcTimeDerivatives(*context, rate);
      const bool adapts = freeze < 0.5 && taut > 0.5;
      EXPECT_EQ(Eigen::Vector3d(rate), adapts ? e.EstimateRate(Eigen::Vector3d::Zero(), u, false)
                                              : Eigen::Vector3d::Zero())
          << "freeze " << freeze << ", taut " << taut;
    }
  }
  // Without the optional inputs there are no such ports.
  const DisturbanceEstimator plain;
  EXPECT_EQ(plain.num_input_ports(), 1);
}

TEST(DisturbanceAdaptiveControlLawTest, IsVarParamMinusTheEstimatedForce) {
  const ControllerModel model;
  const PaperGainSchedule schedule;
  const ParameterAdaptiveControlLaw nominal(model, schedule);
  DisturbanceCompensation compensation;
  EXPECT_EQ(compensation.swing_reference, SwingReference::kZero);  // the options are off
  const DisturbanceAdaptiveControlLaw law(model, schedule, compensation);
  compensation.drag_compensation = true;
  const DisturbanceAdaptiveControlLaw with_drag(model, schedule, compensation);
  SlungLoadDynamics::SwingVector swing;
  swing << 0.2, -0.1, 0.3, 0.4;
  const auto x = SlungLoadDynamics::MakeState(Eigen::Vector3d(0.1, -0.2, 0.3),
                                              Eigen::Vector3d(0.5, -0.4, 0.2), swing);
  ReferenceSample ref;
  ref.position = Eigen::Vector3d(1, 1, 1);
  ref.velocity = Eigen::Vector3d(0.1, 0, 0);
  ref.acceleration = Eigen::Vector3d(0, 0.2, 0);
  const double m_hat = 0.7;
  const Eigen::Vector3d d_hat(0.3, -0.5, 0.8);
  PositionControlOutput a, b, c, zero;
  nominal.Compute(x, ref, m_hat, &a);
  law.Compute(x, ref, m_hat, &zero);
  law.ComputeWithDisturbance(x, ref, m_hat, d_hat, &b);
  with_drag.ComputeWithDisturbance(x, ref, m_hat, d_hat, &c);
  EXPECT_EQ(zero.force, a.force);  // δ̂ = 0: the var-param law exactly
  const Eigen::Vector3d n = x.segment<3>(SlungLoadState::kCableDirection).normalized();
  const Eigen::Vector3d expected =
      a.force -
      (model.quadrotor_mass * Eigen::Matrix3d::Identity() + m_hat * n * n.transpose()) * d_hat;
  EXPECT_LT((b.force - expected).norm(), 1e-12);
  EXPECT_NEAR(b.thrust, b.force.norm(), 1e-12);
  EXPECT_LT((b.desired_attitude.col(2) - b.force.normalized()).norm(), 1e-12);
  EXPECT_EQ(b.u_q, a.u_q);  // the estimators see the same u_q
  const Eigen::Vector3d v = x.segment<3>(SlungLoadState::kVelocity);
  const Eigen::Vector3d drag = -0.172 * v - 0.0025 * v.norm() * v;
  EXPECT_LT((c.force - (b.force - drag)).norm(), 1e-12);
}

TEST(DisturbanceAdaptiveControlLawTest, SwingReferenceHangsThePayloadStillUnderTheAcceleration) {
  // Under a constant acceleration a payload hangs still below the vehicle when the cable lies
  // along −(p̈_d + g e3). At that swing, with m̂ = m_p, e_p = 0, ė_p = 0 and R = R_d, the
  // acceleration reference commands u_L = 0, and the plant's own equations (not the law's
  // model) give p̈_q = p̈_d and n̈ = 0. The zero reference pulls the cable back instead.
  const ControllerModel model;
  const PaperGainSchedule schedule;
  DisturbanceCompensation compensation;
  const DisturbanceAdaptiveControlLaw vertical(model, schedule, compensation);
  compensation.swing_reference = SwingReference::kAcceleration;
  const DisturbanceAdaptiveControlLaw law(model, schedule, compensation);
  SlungLoadParameters plant;
  plant.payload_mass = 0.7;
  const SlungLoadDynamics dynamics(plant);
  for (const Eigen::Vector3d& a :
       {Eigen::Vector3d(1.2, -0.7, 0.5), Eigen::Vector3d(-2.0, 0.3, -1.5),
        Eigen::Vector3d(0.0, 3.0, 0.0), Eigen::Vector3d(0.4, 0.0, 2.0)}) {
    const Eigen::Vector2d gamma_d = EquilibriumSwing(a, model.gravity);
    SlungLoadDynamics::SwingVector swing;
    swing << gamma_d, 0.0, 0.0;
    Eigen::Vector3d n, n_dot;
    SlungLoadDynamics::CableFromSwing(swing, &n, &n_dot);
    EXPECT_LT((n + (a + model.gravity * Eigen::Vector3d::UnitZ()).normalized()).norm(), 1e-12);
    ReferenceSample ref;
    ref.position = Eigen::Vector3d(1, 2, 3);
    ref.velocity = Eigen::Vector3d(0.5, -0.2, 0.1);
    ref.acceleration = a;
    auto x = SlungLoadDynamics::MakeState(ref.position, ref.velocity, swing);
    PositionControlOutput out, zero;
    law.Compute(x, ref, plant.payload_mass, &out);
    vertical.Compute(x, ref, plant.payload_mass, &zero);
    EXPECT_LT(out.u_l.norm(), 1e-12);
    EXPECT_GT(zero.u_l.norm(), 0.5 * schedule.Evaluate(0.7).kpl(0) * gamma_d.norm());
    for (const PositionControlOutput* o : {&out, &zero}) {
      const Eigen::Quaterniond q(o->desired_attitude);
      x.segment<4>(SlungLoadState::kQuaternion) << q.w(), q.x(), q.y(), q.z();
      SlungLoadInput u;
      u.thrust = o->thrust;
      SlungLoadEvaluation e;
      dynamics.Evaluate(x, u, &e);
      const double error = (e.quadrotor_acceleration - a).norm();
      const double n_ddot = e.derivative.segment<3>(SlungLoadState::kCableRate).norm();
      if (o == &out) {
        EXPECT_LT(error, 1e-12) << a.transpose();
        EXPECT_LT(n_ddot, 1e-12) << a.transpose();
      } else {
        // The pull is L K_pL γ_d to first order.
        EXPECT_GT(error, 0.5 * model.cable_length * schedule.Evaluate(0.7).kpl(0) * gamma_d.norm())
            << a.transpose();
      }
    }
  }
  // No hanging equilibrium when the reference falls faster than g: the reference is vertical.
  EXPECT_EQ(EquilibriumSwing(Eigen::Vector3d(1.0, 0.0, -10.0), 9.81), Eigen::Vector2d::Zero());
}

// A steady wind on a vehicle at rest is a constant force F = μ1 w + μ2 |w| w on the quadrotor
// (no payload drag). Flies `yaml` for `duration` and returns plant position, m̂ and δ̂.
struct Equilibrium {
  Eigen::Vector3d position, disturbance;
  double mass = 0.0;
};

Equilibrium Fly(const Scenario& s, double duration) {
  ClosedLoop loop = BuildClosedLoop(s, false);
  Simulator simulator(*loop.diagram, nullptr, s.integrator);
  simulator.Initialize();
  simulator.AdvanceTo(duration);
  const Context& root = simulator.get_context();
  Equilibrium e;
  e.position = loop.diagram->GetSubsystemContext(*loop.plant, root)
                   .get_continuous_state()
                   .segment<3>(SlungLoadState::kPosition);
  e.mass = loop.diagram->GetSubsystemContext(*loop.mass_estimator, root).get_continuous_state()(0);
  e.disturbance =
      loop.diagram->GetSubsystemContext(*loop.disturbance_estimator, root).get_continuous_state();
  return e;
}

constexpr const char* kSteadyForce = R"(
payload: {mass: 0.5}
initial_state: {position: [1, 1, 1]}
trajectory: {type: set_point, position: [1, 1, 1]}
controller:
  type: disturbance_adaptive
  initial_mass_estimate: 0.5
  disturbance: {rate: [1, 1, 1], leakage: [0, 0, 1]}
wind: {mean: [2, -1.5, 1]}
simulation: {duration: 100}
)";

TEST(DisturbanceAdaptiveFlightTest, NoSteadyOffsetUnderAConstantForceInEveryAxis) {
  const Scenario s = ParseScenario(kSteadyForce, "force.yaml");
  const Eigen::Vector3d w = s.wind.mean;
  const Eigen::Vector3d force = s.drag_mu1 * w + s.drag_mu2 * w.norm() * w;
  const Equilibrium e = Fly(s, 100.0);
  EXPECT_LT((e.position - Eigen::Vector3d::Ones()).norm(), 1e-5);
  // The predicted pair of docs/disturbance.md §4.
  const double mq = s.vehicle.quadrotor_mass, g = s.vehicle.gravity;
  EXPECT_NEAR(e.disturbance.x(), force.x() / mq, 1e-5);
  EXPECT_NEAR(e.disturbance.y(), force.y() / mq, 1e-5);
  EXPECT_NEAR(e.disturbance.z(), 0.0, 1e-5);
  EXPECT_NEAR(e.mass, 0.5 - force.z() / g, 1e-5);
  // The paper's controller keeps the horizontal offset F/(m_q k_p) (vertical: m̂ absorbs it).
  Scenario var_param = s;
  var_param.controller = ControllerType::kVarParam;
  ClosedLoop loop = BuildClosedLoop(var_param, false);
  Simulator simulator(*loop.diagram, nullptr, var_param.integrator);
  simulator.Initialize();
  simulator.AdvanceTo(100.0);
  const Eigen::Vector3d p = loop.diagram->GetSubsystemContext(*loop.plant, simulator.get_context())
                                .get_continuous_state()
                                .segment<3>(SlungLoadState::kPosition);
  EXPECT_NEAR(p.x() - 1.0, force.x() / mq, 1e-3);  // k_p = 1
  EXPECT_NEAR(p.y() - 1.0, force.y() / mq, 1e-3);
}

TEST(DisturbanceAdaptiveFlightTest, VerticalForceAndUnknownMassConvergeToThePredictedPair) {
  // From m̂ = 0 with an upward force: the mass estimate takes the steady part (m_p − F_z/g),
  // the leaky vertical estimate returns to zero, and neither drifts over a long flight.
  Scenario s = ParseScenario(kSteadyForce, "force.yaml");
  s.initial_mass_estimate = 0.0;
  s.wind.mean = Eigen::Vector3d(0.0, 0.0, 2.0);
  s.disturbance_estimator.rate = Eigen::Vector3d(1.0, 1.0, 2.0);
  s.disturbance_estimator.leakage = Eigen::Vector3d(0.0, 0.0, 0.5);
  const double fz = s.drag_mu1 * 2.0 + s.drag_mu2 * 4.0;
  const double predicted = 0.5 - fz / s.vehicle.gravity;
  s.duration = 100.0;
  const Equilibrium at100 = Fly(s, 100.0);
  s.duration = 200.0;
  const Equilibrium at200 = Fly(s, 200.0);
  EXPECT_NEAR(at100.mass, predicted, 1e-6);
  EXPECT_NEAR(at100.disturbance.z(), 0.0, 1e-6);
  EXPECT_NEAR(at200.mass, at100.mass, 1e-7);
  EXPECT_NEAR(at200.disturbance.z(), at100.disturbance.z(), 1e-7);
  EXPECT_LT((at200.position - Eigen::Vector3d::Ones()).norm(), 1e-6);
  // Without leakage the vertical loop has an eigenvalue at zero: the direction is neutral.
  const PaperGainSchedule schedule;
  LinearModelParameters model;
  const Eigen::VectorXd neutral =
      VerticalDisturbanceCharacteristicPolynomial(schedule.Evaluate(0.5), 0.5, model, 2.0, 0.0);
  EXPECT_EQ(neutral(4), 0.0);
  const Eigen::VectorXd leaky =
      VerticalDisturbanceCharacteristicPolynomial(schedule.Evaluate(0.5), 0.5, model, 2.0, 0.5);
  EXPECT_GT(leaky(4), 0.0);
}

// A level circle of radius r at rate ω in calm air, flown from the steady state: the payload
// circles as a conical pendulum. Returns, over the last 2 s of `duration`, the largest position
// error, the mean lean of the cable from the vertical and the least cosine between its
// horizontal part and the outward radius.
struct CircleFlight {
  double max_error = 0.0, lean = 0.0, outward = 1.0;
};

CircleFlight FlyCircle(SwingReference reference, double lean0, double duration,
                       double attitude_frequency = 30.0) {
  Scenario s = ParseScenario(R"(
payload: {mass: 1.0}
initial_state: {position: [1, 0, 0], velocity: [0, 0.3, 0]}
trajectory: {type: helix, radius: 1.0, angular_rate: 0.3, climb_rate: 0.0}
controller: {type: disturbance_adaptive, initial_mass_estimate: 1.0}
disturbance: {drag: {enabled: false}}
)",
                             "circle.yaml");
  s.swing_reference = reference;
  s.duration = duration;
  s.attitude_natural_frequency = attitude_frequency;
  // At t = 0 the radius is +x: the cable leans along +x (β = θ) and turns about z at ω.
  s.initial_swing = Eigen::Vector2d(0.0, lean0);
  s.initial_swing_rate = Eigen::Vector2d(-0.3 * std::tan(lean0), 0.0);
  ClosedLoop loop = BuildClosedLoop(s, false);
  Simulator simulator(*loop.diagram, nullptr, s.integrator);
  simulator.Initialize();
  CircleFlight f;
  const int samples = 40;
  for (int i = 0; i <= samples; ++i) {
    const double t = duration - 2.0 + 2.0 * i / samples;
    simulator.AdvanceTo(t);
    const Eigen::VectorXd x =
        loop.diagram->GetSubsystemContext(*loop.plant, simulator.get_context())
            .get_continuous_state();
    const Eigen::Vector3d p = x.segment<3>(SlungLoadState::kPosition);
    const Eigen::Vector3d n = x.segment<3>(SlungLoadState::kCableDirection).normalized();
    const Eigen::Vector3d radius(std::cos(0.3 * t), std::sin(0.3 * t), 0.0);
    f.max_error = std::max(f.max_error, (p - radius).norm());
    f.lean += std::acos(-n.z()) / (samples + 1);
    f.outward = std::min(f.outward, n.head<2>().normalized().dot(radius.head<2>()));
  }
  return f;
}

TEST(DisturbanceAdaptiveFlightTest, SwingReferenceLeansIntoTheTurn) {
  // The payload of a vehicle circling at radius r and rate ω leans outwards by θ with
  // tan θ = (r + L sin θ) ω²/g (the payload circles at r + L sin θ; independent of any
  // controller). The acceleration reference asks for tan θ_d = r ω²/g, the hanging
  // equilibrium under p̈_d, which is θ to within the factor 1 − Lω²/g.
  const double r = 1.0, w = 0.3, length = 1.0, g = 9.81;
  double theta = 0.0;
  for (int i = 0; i < 50; ++i) theta = std::atan((r + length * std::sin(theta)) * w * w / g);
  const double theta_d = EquilibriumSwing(Eigen::Vector3d(-r * w * w, 0, 0), g)(1);
  EXPECT_NEAR(theta_d, std::atan(r * w * w / g), 1e-15);
  const CircleFlight leaning = FlyCircle(SwingReference::kAcceleration, theta, 30.0);
  const CircleFlight vertical = FlyCircle(SwingReference::kZero, theta, 30.0);
  EXPECT_NEAR(leaning.lean, theta, 0.25 * (theta - theta_d));  // θ, not θ_d
  EXPECT_NEAR(vertical.lean, theta, 0.01 * theta);             // on its own, 7 mm wider circle
  EXPECT_GT(leaning.outward, 0.999);
  EXPECT_GT(vertical.outward, 0.999);
  EXPECT_LT(leaning.max_error, 5e-3);
  // Tracking: the zero reference's swing loop pushes with K_pL θ and K_dL γ̇ (|γ̇| = ωθ, in
  // quadrature); leaning into the turn leaves K_pL (θ − θ_d) and K_dL γ̇. With R = R_d (the
  // cascade assumption of the law) the loop is linear and the same on both horizontal axes,
  // so the errors scale by the ratio of these pushes. The attitude loop's lag adds an error
  // that falls as 1/ω_att: the measured ratio tends to the predicted one, its excess halving
  // as the attitude bandwidth doubles.
  const PositionGains k = PaperGainSchedule().Evaluate(1.0);
  const double push_zero = std::hypot(k.kpl(0) * theta, k.kdl(0) * w * theta);
  const double push_lean = std::hypot(k.kpl(0) * (theta - theta_d), k.kdl(0) * w * theta);
  const double predicted = push_lean / push_zero;
  double excess[2];
  for (int i = 0; i < 2; ++i) {
    const double attitude_frequency = 120.0 * (i + 1);
    excess[i] =
        FlyCircle(SwingReference::kAcceleration, theta, 30.0, attitude_frequency).max_error /
            FlyCircle(SwingReference::kZero, theta, 30.0, attitude_frequency).max_error -
        predicted;
  }
  EXPECT_GT(leaning.max_error / vertical.max_error - predicted, excess[0]);
  EXPECT_NEAR(excess[0] / excess[1], 2.0, 0.4);
  EXPECT_LT(excess[1], 0.1 * predicted);
}

TEST(DisturbanceAdaptiveFlightTest, EstimatesHeldWhileRotorsSaturate) {
  // The thrust-limited climb: the rotors saturate early on. The estimates stay bounded and the
  // flight converges once the rotors are free again.
  const Scenario s = ParseScenario(R"(
payload: {mass: 1.2}
trajectory: {type: set_point, position: [1, 1, 1]}
controller: {type: disturbance_adaptive}
rotors: {frame: x, arm_length: 0.17, yaw_coefficient: 0.016, max_thrust: 6.0, time_constant: 0.02}
simulation: {duration: 40}
)",
                                   "limited.yaml");
  ClosedLoop loop = BuildClosedLoop(s, false);
  Simulator simulator(*loop.diagram, nullptr, s.integrator);
  int saturated_samples = 0, moved_while_held = 0;
  Eigen::Vector3d last = Eigen::Vector3d::Zero();
  double last_time = 0.0;
  bool held_before = false;
  const System& hold = loop.diagram->GetSubsystemByName("saturation_check");
  simulator.set_monitor([&](const Context& root) {
    const Eigen::Vector3d d =
        loop.diagram->GetSubsystemContext(*loop.disturbance_estimator, root).get_continuous_state();
    const bool held = loop.diagram->GetSubsystemContext(hold, root).get_discrete_state()(0) > 0.5;
    if (held && held_before && root.get_time() > last_time && (d - last).norm() > 1e-12) {
      ++moved_while_held;
    }
    saturated_samples += held ? 1 : 0;
    held_before = held;
    last = d;
    last_time = root.get_time();
  });
  simulator.Initialize();
  simulator.AdvanceTo(40.0);
  EXPECT_GT(saturated_samples, 0);
  EXPECT_EQ(moved_while_held, 0);
  const Context& root = simulator.get_context();
  const Eigen::Vector3d p = loop.diagram->GetSubsystemContext(*loop.plant, root)
                                .get_continuous_state()
                                .segment<3>(SlungLoadState::kPosition);
  EXPECT_LT((p - Eigen::Vector3d::Ones()).norm(), 1e-2);
  const Eigen::Vector3d d =
      loop.diagram->GetSubsystemContext(*loop.disturbance_estimator, root).get_continuous_state();
  EXPECT_LT(d.cwiseAbs().maxCoeff(), 0.05);  // calm air: nothing left to cancel
}

TEST(DisturbanceAdaptiveFlightTest, EstimatesHeldWhileTheCableIsSlack) {
  // The fast descent of examples/scenarios/fast-descent-slack.yaml slackens the cable in the
  // air; pickup-from-ground.yaml starts with the payload on the ground and the cable slack.
  // Neither m̂ nor δ̂ may move while the cable is slack, even with
  // controller.hold_estimate_when_slack off: this controller always holds them.
  for (const char* file : {"fast-descent-slack.yaml", "pickup-from-ground.yaml"}) {
    Scenario s = LoadScenario(std::string(SLUNG_SOURCE_DIR) + "/examples/scenarios/" + file);
    s.hold_estimate_when_slack = false;
    s.controller = ControllerType::kDisturbanceAdaptive;
    s.disturbance_estimator.rate = Eigen::Vector3d(1.0, 1.0, 1.0);
    ClosedLoop loop = BuildClosedLoop(s, false);
    Simulator simulator(*loop.diagram, nullptr, s.integrator);
    int slack_steps = 0, moved_while_slack = 0, moved_while_taut = 0;
    Eigen::Vector4d last = Eigen::Vector4d::Zero();
    bool slack_before = false;
    simulator.set_monitor([&](const Context& root) {
      Eigen::Vector4d estimates;
      estimates << loop.diagram->GetSubsystemContext(*loop.mass_estimator, root)
                       .get_continuous_state()(0),
          loop.diagram->GetSubsystemContext(*loop.disturbance_estimator, root)
              .get_continuous_state();
      const bool slack = loop.plant->cable_taut_output().Eval(
                             loop.diagram->GetSubsystemContext(*loop.plant, root))(0) < 0.5;
      const bool moved = (estimates - last).norm() > 1e-12;
      if (slack && slack_before && moved) ++moved_while_slack;
      if (!slack && !slack_before && moved) ++moved_while_taut;
      slack_steps += slack ? 1 : 0;
      slack_before = slack;
      last = estimates;
    });
    simulator.Initialize();
    simulator.AdvanceTo(s.duration);
    EXPECT_GT(slack_steps, 0) << file;
    EXPECT_EQ(moved_while_slack, 0) << file;
    EXPECT_GT(moved_while_taut, 0) << file;  // the hold is not stuck on
  }
}

TEST(DisturbanceAdaptiveFlightTest, RightHandSideOfTheClosedLoopDoesNotAllocate) {
  if (!test::kAllocationCounting) GTEST_SKIP() << "allocation counting is off under sanitizers";
  // The built loop in gusty wind with payload drag, drag compensation, a vertical rate and
  // lagged, saturating rotors: every block CVODE evaluates, wired as `slung simulate` wires it.
  const Scenario s = ParseScenario(R"(
payload: {mass: 1.0}
trajectory: {type: set_point, position: [1, 1, 1]}
controller:
  type: disturbance_adaptive
  drag_compensation: true
  disturbance: {rate: [1, 1, 1], leakage: [0, 0, 1]}
rotors: {frame: x, arm_length: 0.17, yaw_coefficient: 0.016, max_thrust: 6.0, time_constant: 0.02}
wind:
  mean: [3, 0, 0]
  turbulence: {sigma: [1.5, 1.5, 0.77], scale_length: [23, 23, 3], airspeed: 3}
  gusts: [{start: 0, duration: 2, amplitude: 3, direction: [0, 1, 0]}]
  payload_drag: {enabled: true}
)",
                                   "alloc.yaml");
  ClosedLoop loop = BuildClosedLoop(s, true);
  Simulator simulator(*loop.diagram, nullptr, s.integrator);
  simulator.Initialize();
  simulator.AdvanceTo(0.5);  // past the first samples: every cache sized, the gust under way
  Context& root = simulator.get_mutable_context();
  Eigen::VectorXd xdot(loop.diagram->num_continuous_states());
  loop.diagram->CalcTimeDerivatives(root, xdot);
  const Eigen::VectorXd x0 = root.get_continuous_state();
  double sink = 0.0;
  const long allocations = test::CountAllocations([&] {
    for (int i = 0; i < 50; ++i) {
      root.SetTime(0.5 + 0.01 * i);
      root.get_mutable_continuous_state()(2) = x0(2) + 0.01 * i;
      loop.diagram->CalcTimeDerivatives(root, xdot);
      sink += xdot.sum();
    }
  });
  EXPECT_EQ(allocations, 0);
  EXPECT_TRUE(std::isfinite(sink));
}

TEST(DisturbanceAdaptiveKeysTest, BadGainsNameTheKey) {
  auto parse = [](const std::string& controller) {
    return ParseScenario("controller: {type: disturbance_adaptive, " + controller + "}\n",
                         "gains.yaml");
  };
  EXPECT_THAT([&] { parse("disturbance: {rate: [1, -1, 0]}"); },
              ThrowsMessage<ConfigError>(HasSubstr("key 'controller.disturbance.rate'")));
  EXPECT_THAT([&] { parse("disturbance: {rate: [1, 1, 2], leakage: [0, 0, 0]}"); },
              ThrowsMessage<ConfigError>(HasSubstr("key 'controller.disturbance.leakage'")));
  EXPECT_THAT([&] { parse("disturbance: {max_acceleration: 0}"); },
              ThrowsMessage<ConfigError>(HasSubstr("controller.disturbance.max_acceleration")));
  EXPECT_THAT([] { ParseScenario("controller: {drag_compensation: true}\n", "vp.yaml"); },
              ThrowsMessage<ConfigError>(HasSubstr("controller.drag_compensation")));
  EXPECT_THAT([&] { parse("swing_reference: sideways"); },
              ThrowsMessage<ConfigError>(HasSubstr("key 'controller.swing_reference'")));
  EXPECT_THAT([] { ParseScenario("controller: {swing_reference: zero}\n", "vp.yaml"); },
              ThrowsMessage<ConfigError>(HasSubstr("controller.swing_reference")));
  EXPECT_EQ(parse("drag_compensation: false").swing_reference, SwingReference::kAcceleration);
  const Scenario s =
      parse("drag_compensation: true, swing_reference: zero, disturbance: {rate: [2, 2, 1]}");
  EXPECT_TRUE(s.drag_compensation);
  EXPECT_EQ(s.swing_reference, SwingReference::kZero);
  EXPECT_EQ(s.disturbance_estimator.rate, Eigen::Vector3d(2, 2, 1));
  nlohmann::json resolved = ScenarioToJson(s);
  EXPECT_EQ(resolved["controller"]["disturbance"]["rate"], nlohmann::json::array({2.0, 2.0, 1.0}));
  resolved["controller"].erase("gain_schedule_description");
  EXPECT_EQ(ScenarioToJson(ParseScenario(resolved.dump(), "r.json")), ScenarioToJson(s));
}

}  // namespace
}  // namespace slung
