#include "systems/plant/quadrotor_slung_load_plant.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "systems/framework/context.h"
#include "systems/framework/diagram.h"
#include "systems/framework/diagram_builder.h"
#include "systems/framework/leaf_system.h"
#include "systems/simulation/simulation_error.h"
#include "systems/simulation/simulator.h"

namespace slung {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Eigen::Vector4d;
using Eigen::VectorXd;

constexpr double kPi = 3.14159265358979323846;

Matrix3d RotationOf(const Eigen::Ref<const VectorXd>& state) {
  return Eigen::Quaterniond(state[12], state[13], state[14], state[15])
      .normalized()
      .toRotationMatrix();
}

// Total mechanical energy, written out from the state (normalised "state" output).
double Energy(const SlungLoadParameters& p, const VectorXd& x) {
  const Vector3d v = x.segment<3>(3);
  const Vector3d vl = v + p.cable_length * x.segment<3>(9);
  const Vector3d w = x.segment<3>(16);
  const double zl = x[2] + p.cable_length * x[8];
  return 0.5 * p.quadrotor_mass * v.squaredNorm() + 0.5 * p.payload_mass * vl.squaredNorm() +
         0.5 * (w.array().square() * p.inertia_diagonal.array()).sum() +
         p.gravity * (p.quadrotor_mass * x[2] + p.payload_mass * zl);
}

// Smooth time-varying inputs for the plant: thrust, torque, force_quadrotor, force_payload.
class InputSignals final : public LeafSystem {
 public:
  using Signal = std::function<void(double t, VectorXd* value)>;
  InputSignals(Signal thrust, Signal torque, Signal force_quadrotor, Signal force_payload)
      : LeafSystem("inputs"),
        signals_{std::move(thrust), std::move(torque), std::move(force_quadrotor),
                 std::move(force_payload)} {
    DeclareVectorOutputPort("thrust", 1, &InputSignals::CalcThrust, DirectFeedthrough::kNo);
    DeclareVectorOutputPort("torque", 3, &InputSignals::CalcTorque, DirectFeedthrough::kNo);
    DeclareVectorOutputPort("force_quadrotor", 3, &InputSignals::CalcForceQuadrotor,
                            DirectFeedthrough::kNo);
    DeclareVectorOutputPort("force_payload", 3, &InputSignals::CalcForcePayload,
                            DirectFeedthrough::kNo);
  }
  static Signal Constant(VectorXd value) {
    return [value](double, VectorXd* out) { *out = value; };
  }

 private:
  void CalcThrust(const Context& c, VectorXd* v) const { signals_[0](c.get_time(), v); }
  void CalcTorque(const Context& c, VectorXd* v) const { signals_[1](c.get_time(), v); }
  void CalcForceQuadrotor(const Context& c, VectorXd* v) const { signals_[2](c.get_time(), v); }
  void CalcForcePayload(const Context& c, VectorXd* v) const { signals_[3](c.get_time(), v); }
  std::vector<Signal> signals_;
};

// Integrates the power of all applied inputs as a continuous state, so that the integrator
// treats it like the plant's own state: P = f (R e3)·v_q + τ·Ω + F_q·v_q + F_l·v_l.
class PowerIntegrator final : public LeafSystem {
 public:
  PowerIntegrator() : LeafSystem("work") {
    DeclareVectorInputPort("state", 19);
    DeclareVectorInputPort("payload", 6);
    DeclareVectorInputPort("thrust", 1);
    DeclareVectorInputPort("torque", 3);
    DeclareVectorInputPort("force_quadrotor", 3);
    DeclareVectorInputPort("force_payload", 3);
    DeclareContinuousState(VectorXd::Zero(1));
  }

 private:
  void DoCalcTimeDerivatives(const Context& context,
                             Eigen::Ref<VectorXd> derivatives) const override {
    const VectorXd& x = get_input_port(0).Eval(context);
    const VectorXd& payload = get_input_port(1).Eval(context);
    const double f = get_input_port(2).Eval(context)[0];
    const Vector3d tau = get_input_port(3).Eval(context);
    const Vector3d fq = get_input_port(4).Eval(context);
    const Vector3d fl = get_input_port(5).Eval(context);
    const Vector3d v = x.segment<3>(3);
    derivatives[0] = f * RotationOf(x).col(2).dot(v) + tau.dot(x.segment<3>(16)) + fq.dot(v) +
                     fl.dot(payload.tail<3>());
  }
};

// The external force on the quadrotor that keeps it from accelerating: with p̈_q = 0 the
// payload's radial equation gives T = m_p (L |ṅ|² − g n_z) (F_l = 0), and the quadrotor's
// Newton equation 0 = f R e3 − m_q g e3 + F_q + T n then fixes F_q.
class PositionHolder final : public LeafSystem {
 public:
  explicit PositionHolder(const SlungLoadParameters& p) : LeafSystem("holder"), p_(p) {
    DeclareVectorInputPort("state", 19);
    DeclareVectorInputPort("thrust", 1);
    DeclareVectorOutputPort("force", 3, &PositionHolder::CalcForce, DirectFeedthrough::kYes);
  }

 private:
  void CalcForce(const Context& context, VectorXd* value) const {
    const VectorXd& x = get_input_port(0).Eval(context);
    const double f = get_input_port(1).Eval(context)[0];
    const Vector3d n = x.segment<3>(6);
    const double tension =
        p_.payload_mass * (p_.cable_length * x.segment<3>(9).squaredNorm() - p_.gravity * n.z());
    *value = -f * RotationOf(x).col(2) + p_.quadrotor_mass * p_.gravity * Vector3d::UnitZ() -
             tension * n;
  }
  SlungLoadParameters p_;
};

struct Rig {
  std::unique_ptr<Diagram> diagram;
  const QuadrotorSlungLoadPlant* plant = nullptr;
  const PowerIntegrator* work = nullptr;
};

// Plant driven by `inputs`; optionally a PositionHolder supplies force_quadrotor instead of
// the signal, and a PowerIntegrator measures the input work.
Rig MakeRig(const SlungLoadParameters& p, const VectorXd& x0, std::unique_ptr<InputSignals> in,
            bool hold_position, bool measure_work) {
  DiagramBuilder builder;
  auto* plant = builder.AddSystem<QuadrotorSlungLoadPlant>(p, x0);
  auto* inputs = builder.AddSystem(std::move(in));
  builder.Connect(inputs->GetOutputPort("thrust"), plant->thrust_input());
  builder.Connect(inputs->GetOutputPort("torque"), plant->torque_input());
  builder.Connect(inputs->GetOutputPort("force_payload"), plant->force_payload_input());
  if (hold_position) {
    auto* holder = builder.AddSystem<PositionHolder>(p);
    builder.Connect(plant->state_output(), holder->get_input_port(0));
    builder.Connect(inputs->GetOutputPort("thrust"), holder->get_input_port(1));
    builder.Connect(holder->get_output_port(), plant->force_quadrotor_input());
  } else {
    builder.Connect(inputs->GetOutputPort("force_quadrotor"), plant->force_quadrotor_input());
  }
  Rig rig;
  rig.plant = plant;
  if (measure_work) {
    auto* work = builder.AddSystem<PowerIntegrator>();
    builder.Connect(plant->state_output(), work->get_input_port(0));
    builder.Connect(plant->payload_output(), work->get_input_port(1));
    builder.Connect(inputs->GetOutputPort("thrust"), work->get_input_port(2));
    builder.Connect(inputs->GetOutputPort("torque"), work->get_input_port(3));
    builder.Connect(inputs->GetOutputPort("force_quadrotor"), work->get_input_port(4));
    builder.Connect(inputs->GetOutputPort("force_payload"), work->get_input_port(5));
    rig.work = work;
  }
  rig.diagram = builder.Build();
  return rig;
}

std::unique_ptr<InputSignals> HoverInputs(const SlungLoadParameters& p) {
  VectorXd thrust(1);
  thrust << (p.quadrotor_mass + p.payload_mass) * p.gravity;
  return std::make_unique<InputSignals>(
      InputSignals::Constant(thrust), InputSignals::Constant(VectorXd::Zero(3)),
      InputSignals::Constant(VectorXd::Zero(3)), InputSignals::Constant(VectorXd::Zero(3)));
}

SimulatorConfig TightCvode(double rtol) {
  SimulatorConfig config;
  config.integrator = SimulatorConfig::Integrator::kCvodeAdams;
  config.relative_tolerance = rtol;
  config.absolute_tolerance = rtol;
  config.max_steps = 1000000;
  return config;
}

// Test (1): the change of total mechanical energy equals the work of the inputs.
TEST(QuadrotorSlungLoadPlantTest, EnergyChangeEqualsInputWork) {
  const SlungLoadParameters p;
  const double hover = (p.quadrotor_mass + p.payload_mass) * p.gravity;
  auto inputs = std::make_unique<InputSignals>(
      [hover](double t, VectorXd* v) { (*v)[0] = hover * (1.0 + 0.3 * std::sin(1.7 * t)); },
      [](double t, VectorXd* v) {
        *v << 2e-3 * std::sin(2.1 * t), -1.5e-3 * std::cos(1.3 * t), 1e-3 * std::sin(0.7 * t);
      },
      [](double t, VectorXd* v) { *v << 0.8 * std::cos(0.9 * t), 0.5 * std::sin(1.1 * t), 0.0; },
      [](double t, VectorXd* v) { *v << -0.3 * std::sin(1.4 * t), 0.2, 0.4 * std::cos(t); });
  const VectorXd x0 = QuadrotorSlungLoadPlant::MakeState(
      Vector3d(0.5, -1, 2), Vector3d(0.3, 0.1, -0.2),
      SlungLoadDynamics::SwingVector(0.4, -0.3, 0.5, -0.8), Vector4d(0.99, 0.05, -0.08, 0.1),
      Vector3d(0.2, -0.1, 0.3));
  Rig rig = MakeRig(p, x0, std::move(inputs), /*hold_position=*/false, /*measure_work=*/true);
  Simulator simulator(*rig.diagram, nullptr, TightCvode(1e-11));
  const auto state_of = [&](const Context& root) {
    return rig.plant->state_output().Eval(rig.diagram->GetSubsystemContext(*rig.plant, root));
  };
  const double e0 = Energy(p, state_of(simulator.get_context()));
  double max_power = 0.0;
  double previous_work = 0.0, previous_time = 0.0;
  simulator.set_monitor([&](const Context& root) {
    const double w = rig.diagram->GetSubsystemContext(*rig.work, root).get_continuous_state()[0];
    const double dt = root.get_time() - previous_time;
    if (dt > 0) max_power = std::max(max_power, std::abs(w - previous_work) / dt);
    previous_work = w;
    previous_time = root.get_time();
  });
  simulator.AdvanceTo(6.0);
  const Context& root = simulator.get_context();
  const double e1 = Energy(p, state_of(root));
  const double work = rig.diagram->GetSubsystemContext(*rig.work, root).get_continuous_state()[0];
  // The run must exercise the power balance: significant work and swing.
  EXPECT_GT(std::abs(work), 10.0);
  EXPECT_GT(max_power, 5.0);
  EXPECT_NEAR(e1 - e0, work, 1e-7 * std::abs(work)) << "E0 " << e0 << " E1 " << e1;
}

// Times of the upward zero crossings of a sampled signal y with derivative yd, located by
// cubic Hermite interpolation between samples.
class ZeroCrossings {
 public:
  void Add(double t, double y, double yd) {
    if (!t_.empty() && y_.back() < 0.0 && y >= 0.0) {
      const double t0 = t_.back(), y0 = y_.back(), d0 = yd_.back();
      const double h = t - t0;
      const auto hermite = [&](double s) {
        const double s2 = s * s, s3 = s2 * s;
        return (2 * s3 - 3 * s2 + 1) * y0 + (s3 - 2 * s2 + s) * h * d0 + (-2 * s3 + 3 * s2) * y +
               (s3 - s2) * h * yd;
      };
      double lo = 0.0, hi = 1.0;
      for (int i = 0; i < 60; ++i) {
        const double mid = 0.5 * (lo + hi);
        (hermite(mid) < 0.0 ? lo : hi) = mid;
      }
      crossings_.push_back(t0 + 0.5 * (lo + hi) * h);
    }
    t_.push_back(t);
    y_.push_back(y);
    yd_.push_back(yd);
  }
  const std::vector<double>& crossings() const { return crossings_; }
  double MeanPeriod() const {
    return (crossings_.back() - crossings_.front()) / static_cast<double>(crossings_.size() - 1);
  }

 private:
  std::vector<double> t_, y_, yd_, crossings_;
};

// Simulates a small swing in α and returns the measured angular frequency.
double MeasureSwingFrequency(const SlungLoadParameters& p, bool hold_position,
                             double* quad_displacement) {
  const Vector3d p0(0, 0, 1);
  const VectorXd x0 = QuadrotorSlungLoadPlant::MakeState(p0, /*alpha=*/0.01);
  Rig rig = MakeRig(p, x0, HoverInputs(p), hold_position, /*measure_work=*/false);
  SimulatorConfig config = TightCvode(1e-10);
  config.max_step_size = 0.02;
  Simulator simulator(*rig.diagram, nullptr, config);
  ZeroCrossings crossings;
  simulator.set_monitor([&](const Context& root) {
    const Context& c = rig.diagram->GetSubsystemContext(*rig.plant, root);
    const VectorXd& swing = rig.plant->swing_output().Eval(c);
    crossings.Add(root.get_time(), swing[0], swing[2]);
  });
  simulator.AdvanceTo(20.0);
  EXPECT_GE(crossings.crossings().size(), 5u);
  const Context& c = rig.diagram->GetSubsystemContext(*rig.plant, simulator.get_context());
  *quad_displacement = (rig.plant->state_output().Eval(c).head<3>() - p0).norm();
  return 2 * kPi / crossings.MeanPeriod();
}

// Test (4a): with the quadrotor held in place the payload is a simple pendulum, ω² = g/L.
TEST(QuadrotorSlungLoadPlantTest, SwingFrequencyWithQuadrotorHeldIsSqrtGOverL) {
  SlungLoadParameters p;
  p.cable_length = 0.8;
  double displacement = 0.0;
  const double omega = MeasureSwingFrequency(p, /*hold_position=*/true, &displacement);
  EXPECT_LT(displacement, 1e-6);
  EXPECT_NEAR(omega, std::sqrt(p.gravity / p.cable_length), 1e-4 * omega);
}

// Test (4b): free quadrotor, thrust (m_q + m_p) g at fixed attitude: ω² = (m_q + m_p) g/(m_q L).
TEST(QuadrotorSlungLoadPlantTest, SwingFrequencyWithFreeQuadrotorUsesReducedMass) {
  SlungLoadParameters p;
  p.payload_mass = 1.0;
  double displacement = 0.0;
  const double omega = MeasureSwingFrequency(p, /*hold_position=*/false, &displacement);
  const double expected = std::sqrt((p.quadrotor_mass + p.payload_mass) * p.gravity /
                                    (p.quadrotor_mass * p.cable_length));
  EXPECT_NEAR(omega, expected, 1e-4 * omega);
  // The quadrotor swings against the payload: it must move, unlike in the held case.
  EXPECT_GT(displacement, 1e-4);
}

// Test (3) through the system: hover is an equilibrium with T = m_p g.
TEST(QuadrotorSlungLoadPlantTest, HoverHasZeroDerivativesAndTensionEqualsPayloadWeight) {
  const SlungLoadParameters p;
  const QuadrotorSlungLoadPlant plant(p, QuadrotorSlungLoadPlant::MakeState(Vector3d(1, 2, 3)));
  auto context = plant.CreateDefaultContext();
  plant.thrust_input().FixValue(context.get(), (p.quadrotor_mass + p.payload_mass) * p.gravity);
  plant.torque_input().FixValue(context.get(), Vector3d::Zero());
  plant.force_quadrotor_input().FixValue(context.get(), Vector3d::Zero());
  plant.force_payload_input().FixValue(context.get(), Vector3d::Zero());
  VectorXd xdot(19);
  plant.CalcTimeDerivatives(*context, xdot);
  EXPECT_LT(xdot.cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_NEAR(plant.tension_output().Eval(*context)[0], p.payload_mass * p.gravity, 1e-13);
  EXPECT_LT(plant.acceleration_output().Eval(*context).norm(), 1e-14);
  EXPECT_EQ(plant.CheckInvariants(*context), "");
  const VectorXd& payload = plant.payload_output().Eval(*context);
  EXPECT_LT((payload.head<3>() - Vector3d(1, 2, 3 - p.cable_length)).norm(), 1e-15);
  EXPECT_LT(payload.tail<3>().norm(), 1e-15);
  EXPECT_LT(plant.swing_output().Eval(*context).norm(), 1e-15);

  // A heavier payload in this context only: T = m_p g, and hover thrust now accelerates down.
  plant.SetPayloadMass(context.get(), 1.0);
  EXPECT_EQ(plant.payload_mass(*context), 1.0);
  EXPECT_EQ(plant.GetParameters(*context).payload_mass, 1.0);
  EXPECT_EQ(plant.default_parameters().payload_mass, p.payload_mass);
  const double total = p.quadrotor_mass + 1.0;
  const double az = ((p.quadrotor_mass + p.payload_mass) * p.gravity - total * p.gravity) / total;
  EXPECT_NEAR(plant.acceleration_output().Eval(*context)[2], az, 1e-13);
  EXPECT_NEAR(plant.tension_output().Eval(*context)[0], 1.0 * (p.gravity + az), 1e-13);
  EXPECT_THROW(plant.SetPayloadMass(context.get(), -0.1), std::invalid_argument);
  EXPECT_THROW(plant.SetPayloadMass(context.get(), std::nan("")), std::invalid_argument);
  EXPECT_EQ(plant.payload_mass(*context), 1.0);
}

// The tension output does not read the torque (the torque only turns the vehicle), and equals
// the tension of a full evaluation of the equations of motion.
TEST(QuadrotorSlungLoadPlantTest, TensionDoesNotDependOnTheTorque) {
  const SlungLoadParameters p;
  const VectorXd x = QuadrotorSlungLoadPlant::MakeState(
      Vector3d(1, 2, 3), Vector3d(0.3, -0.1, 0.2),
      SlungLoadDynamics::SwingVector(0.2, -0.1, 0.5, 0.3), Eigen::Vector4d(0.9, 0.1, -0.2, 0.3),
      Vector3d(0.4, -0.5, 0.6));
  const QuadrotorSlungLoadPlant plant(p, x);
  auto context = plant.CreateDefaultContext();
  plant.thrust_input().FixValue(context.get(), 25.0);
  plant.force_quadrotor_input().FixValue(context.get(), Vector3d(0.5, -1.0, 0.2));
  plant.force_payload_input().FixValue(context.get(), Vector3d(-0.3, 0.4, 0.1));
  SlungLoadInput u;
  u.thrust = 25.0;
  u.force_quadrotor = Vector3d(0.5, -1.0, 0.2);
  u.force_payload = Vector3d(-0.3, 0.4, 0.1);
  // Without a torque input the tension is still defined (it is not read).
  const double tension = plant.tension_output().Eval(*context)[0];
  for (const Vector3d& torque : {Vector3d(0, 0, 0), Vector3d(3, -2, 1)}) {
    plant.torque_input().FixValue(context.get(), torque);
    u.torque = torque;
    SlungLoadEvaluation full;
    SlungLoadDynamics::Evaluate(p, x, u, &full);
    EXPECT_EQ(plant.tension_output().Eval(*context)[0], tension);
    EXPECT_EQ(full.tension, tension);
  }
}

TEST(QuadrotorSlungLoadPlantTest, PortsHaveDeclaredNamesSizesAndFeedthrough) {
  const QuadrotorSlungLoadPlant plant;
  EXPECT_EQ(plant.name(), "plant");
  EXPECT_EQ(plant.num_continuous_states(), 19);
  EXPECT_EQ(plant.GetInputPort("thrust").size(), 1);
  EXPECT_EQ(plant.GetInputPort("torque").size(), 3);
  EXPECT_EQ(plant.GetInputPort("force_quadrotor").size(), 3);
  EXPECT_EQ(plant.GetInputPort("force_payload").size(), 3);
  const struct {
    const char* name;
    int size;
    bool feedthrough;
  } outputs[] = {{"state", 19, false},
                 {"swing", 4, false},
                 {"payload", 6, false},
                 {"acceleration", 3, true},
                 {"tension", 1, true}};
  for (const auto& o : outputs) {
    EXPECT_EQ(plant.GetOutputPort(o.name).size(), o.size) << o.name;
    EXPECT_EQ(plant.GetOutputPort(o.name).direct_feedthrough(), o.feedthrough) << o.name;
  }
  SlungLoadParameters bad;
  bad.cable_length = 0;
  EXPECT_THROW(QuadrotorSlungLoadPlant{bad}, std::invalid_argument);
  EXPECT_THROW(QuadrotorSlungLoadPlant(SlungLoadParameters{}, VectorXd::Zero(19)),
               std::invalid_argument);
  EXPECT_THROW(QuadrotorSlungLoadPlant(SlungLoadParameters{}, VectorXd::Ones(18)),
               std::invalid_argument);
}

TEST(QuadrotorSlungLoadPlantTest, StateOutputIsNormalisedAndSwingMatchesInitialCondition) {
  const SlungLoadParameters p;
  const QuadrotorSlungLoadPlant plant(p);
  auto context = plant.CreateDefaultContext();
  VectorXd x = QuadrotorSlungLoadPlant::MakeState(Vector3d(0, 0, 5), 0.3, -0.2, 0.7, 0.4);
  const VectorXd clean = x;
  x.segment<3>(6) *= 1.1;  // drift off the sphere and off the tangent plane
  x.segment<3>(9) += 0.05 * clean.segment<3>(6);
  x.segment<4>(12) *= 0.9;
  context->SetContinuousState(x);
  const VectorXd& y = plant.state_output().Eval(*context);
  EXPECT_LT((y - clean).norm(), 1e-14);
  EXPECT_LT((plant.swing_output().Eval(*context) - Vector4d(0.3, -0.2, 0.7, 0.4)).norm(), 1e-14);
}

TEST(QuadrotorSlungLoadPlantTest, HorizontalCableGivesFiniteDerivatives) {
  const QuadrotorSlungLoadPlant plant;
  auto context = plant.CreateDefaultContext();
  context->SetContinuousState(
      QuadrotorSlungLoadPlant::MakeState(Vector3d::Zero(), 0.0, kPi / 2, 1.0, 0.5));
  plant.thrust_input().FixValue(context.get(), 12.0);
  plant.torque_input().FixValue(context.get(), Vector3d(0.01, 0, 0));
  plant.force_quadrotor_input().FixValue(context.get(), Vector3d::Zero());
  plant.force_payload_input().FixValue(context.get(), Vector3d::Zero());
  VectorXd xdot(19);
  plant.CalcTimeDerivatives(*context, xdot);
  EXPECT_TRUE(xdot.allFinite());
  EXPECT_TRUE(plant.swing_output().Eval(*context).allFinite());
  EXPECT_TRUE(std::isfinite(plant.tension_output().Eval(*context)[0]));
}

TEST(QuadrotorSlungLoadPlantTest, NonFiniteStateIsReported) {
  const QuadrotorSlungLoadPlant plant;
  auto context = plant.CreateDefaultContext();
  plant.thrust_input().FixValue(context.get(), 10.0);
  plant.torque_input().FixValue(context.get(), Vector3d::Zero());
  plant.force_quadrotor_input().FixValue(context.get(), Vector3d::Zero());
  plant.force_payload_input().FixValue(context.get(), Vector3d::Zero());
  VectorXd x = context->get_continuous_state();
  x[4] = std::nan("");
  context->SetContinuousState(x);
  EXPECT_NE(plant.CheckInvariants(*context).find("not finite"), std::string::npos);
}

// Vertical cable, thrust below the total weight: both bodies fall together at
// a_z = F/(m_q + m_p) − g, which tends to −g as the payload grows. Up to a million times the
// vehicle's mass the plant resolves this; beyond, the cancellation in Eq. (1) eats the digits
// (at 1e40 the vehicle does not move at all) and CheckInvariants reports it.
TEST(QuadrotorSlungLoadPlantTest, PayloadMassBeyondDoublePrecisionIsReported) {
  for (const double mp : {1.0, 1e3, 0.99e6, 1e40}) {
    SlungLoadParameters p;
    p.payload_mass = mp;
    const QuadrotorSlungLoadPlant plant(p);
    auto context = plant.CreateDefaultContext();
    plant.thrust_input().FixValue(context.get(), 10.0);
    plant.torque_input().FixValue(context.get(), Vector3d::Zero());
    plant.force_quadrotor_input().FixValue(context.get(), Vector3d::Zero());
    plant.force_payload_input().FixValue(context.get(), Vector3d::Zero());
    const double exact = 10.0 / (p.quadrotor_mass + mp) - p.gravity;
    const double az = plant.acceleration_output().Eval(*context)[2];
    const std::string problem = plant.CheckInvariants(*context);
    if (mp < 1e6 * p.quadrotor_mass) {
      EXPECT_NEAR(az, exact, 1e-7) << mp;
      EXPECT_EQ(problem, "") << mp;
    } else {
      EXPECT_GT(std::abs(az - exact), 1.0) << "the precision loss the check is for";
      EXPECT_NE(problem.find("lose all precision"), std::string::npos) << problem;
    }
  }
}

// A downward force on the quadrotor ramping as F_z = −20 t: while the cable is taut and
// vertical, both bodies accelerate together at a_z = −20 t/(m_q + m_p) (hover thrust cancels
// gravity), so T = m_p (g + a_z) falls through zero at t* = (m_q + m_p) g/20. There the cable
// goes slack (the "cable slackens" event), and the vehicle, pushed down harder than gravity,
// closes on the payload: the cable stays slack with no tension.
TEST(QuadrotorSlungLoadPlantTest, CableGoesSlackWhenTheTensionFallsThroughZero) {
  const SlungLoadParameters p;
  const double total = p.quadrotor_mass + p.payload_mass;
  VectorXd thrust(1);
  thrust << total * p.gravity;
  auto inputs = std::make_unique<InputSignals>(
      InputSignals::Constant(thrust), InputSignals::Constant(VectorXd::Zero(3)),
      [](double t, VectorXd* v) { *v << 0, 0, -20.0 * t; },
      InputSignals::Constant(VectorXd::Zero(3)));
  Rig rig = MakeRig(p, QuadrotorSlungLoadPlant::MakeState(Vector3d::Zero()), std::move(inputs),
                    false, false);
  SimulatorConfig config = TightCvode(1e-11);
  Simulator simulator(*rig.diagram, nullptr, config);
  const double t_slack = total * p.gravity / 20.0;
  simulator.AdvanceTo(1.5 * t_slack);
  ASSERT_EQ(simulator.witness_events().size(), 1u);
  EXPECT_EQ(simulator.witness_events()[0].description, "plant: cable slackens");
  EXPECT_NEAR(simulator.witness_events()[0].time, t_slack, 1e-9);
  const QuadrotorSlungLoadPlant& plant = *rig.plant;
  const Context& c = rig.diagram->GetSubsystemContext(plant, simulator.get_context());
  EXPECT_EQ(plant.mode(c), QuadrotorSlungLoadPlant::CableMode::kSlack);
  EXPECT_EQ(plant.tension_output().Eval(c)[0], 0.0);
  EXPECT_EQ(plant.mode_output().Eval(c)[0], 1.0);
  // Payload in free fall from t*: its height follows the parabola from the state at t*.
  const double tau = 0.5 * t_slack;
  const double v_star = -10.0 * t_slack * t_slack / total;  // ∫ −20 t/(m_q + m_p) dt
  const double z_star = -20.0 * std::pow(t_slack, 3) / (6.0 * total) - p.cable_length;
  const double z_l = z_star + v_star * tau - 0.5 * p.gravity * tau * tau;
  EXPECT_NEAR(plant.payload_output().Eval(c)[2], z_l, 1e-7);
}

// A hovering vehicle (thrust m_q g) with a vertical cable and an upward force F on the
// payload: taut, both bodies share a_z = (f + F)/(m_q + m_p) − g, so
// T = m_q (m_p g − F)/(m_q + m_p). Rig with F(t) given.
Rig ZeroTensionRig(const SlungLoadParameters& p, InputSignals::Signal payload_force,
                   const VectorXd& x0 = QuadrotorSlungLoadPlant::MakeState(Vector3d::Zero())) {
  VectorXd thrust(1);
  thrust << p.quadrotor_mass * p.gravity;
  auto inputs = std::make_unique<InputSignals>(
      InputSignals::Constant(thrust), InputSignals::Constant(VectorXd::Zero(3)),
      InputSignals::Constant(VectorXd::Zero(3)), std::move(payload_force));
  return MakeRig(p, x0, std::move(inputs), false, false);
}

TEST(QuadrotorSlungLoadPlantTest, PayloadHoveringAtZeroTensionDoesNotChatter) {
  // F = m_p g, the cable tilted and at rest: the vehicle's net force is the cable's alone and
  // the payload's too, so T = 0 in exact arithmetic (any direction), round-off either side of
  // it in the computed one. The cable slackens
  // only when T falls below −1e-9 m_p g (the band the taut-mode check allows), so round-off
  // cannot flip it between taut and slack at every step.
  const SlungLoadParameters p;
  for (auto integrator :
       {SimulatorConfig::Integrator::kCvodeAdams, SimulatorConfig::Integrator::kRungeKutta4}) {
    Rig rig =
        ZeroTensionRig(p, [&p](double, VectorXd* v) { *v << 0, 0, p.payload_mass * p.gravity; });
    SimulatorConfig config;
    config.integrator = integrator;
    Simulator simulator(*rig.diagram, nullptr, config);
    simulator.AdvanceTo(5.0);
    EXPECT_TRUE(simulator.witness_events().empty());
    const Context& c = rig.diagram->GetSubsystemContext(*rig.plant, simulator.get_context());
    EXPECT_EQ(rig.plant->mode(c), QuadrotorSlungLoadPlant::CableMode::kTaut);
    EXPECT_NEAR(rig.plant->tension_output().Eval(c)[0], 0.0, 1e-9 * p.payload_mass * p.gravity);
  }
}

TEST(QuadrotorSlungLoadPlantTest, TensionOscillatingAboutZeroIsStoppedAsChattering) {
  // F = m_p g (0.99 + 0.02 sin 2π·100 t): T changes sign twice per 10-ms period, and the
  // cable goes slack and is snatched taut again about once per period. Every event is
  // localised; a minimum event interval above the period stops the run as chattering
  // (exit 3 in the CLI) naming the cable's event instead of grinding through it.
  const SlungLoadParameters p;
  const auto force = [&p](double t, VectorXd* v) {
    *v << 0, 0, p.payload_mass * p.gravity * (0.99 + 0.02 * std::sin(2.0 * M_PI * 100.0 * t));
  };
  {
    Rig rig = ZeroTensionRig(p, force);
    Simulator simulator(*rig.diagram, nullptr, SimulatorConfig{});
    simulator.AdvanceTo(0.5);
    EXPECT_GE(simulator.witness_events().size(), 40u);
  }
  Rig rig = ZeroTensionRig(p, force);
  SimulatorConfig config;
  config.min_event_interval = 0.05;
  Simulator simulator(*rig.diagram, nullptr, config);
  try {
    simulator.AdvanceTo(0.5);
    ADD_FAILURE() << "no chattering error";
  } catch (const SimulationError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("plant: cable"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("Zeno"));
    EXPECT_LT(e.time(), 0.1);
  }
}

}  // namespace
}  // namespace slung
