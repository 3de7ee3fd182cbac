// The slack cable and its snatch: ballistic flight, impact balances, and convergence of an
// independent stiff elastic cable to the hybrid model.

#include "systems/plant/hybrid_cable.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "systems/framework/diagram_builder.h"
#include "systems/framework/leaf_system.h"
#include "systems/plant/quadrotor_slung_load_plant.h"
#include "systems/simulation/simulator.h"

namespace slung {
namespace {

using Eigen::Vector3d;
using Eigen::VectorXd;
using Plant = QuadrotorSlungLoadPlant;
using StateVector = SlungLoadDynamics::StateVector;

// A state with the vehicle at p, v and the payload at p + L s with velocity v_l, level attitude.
StateVector MakeSlackState(const SlungLoadParameters& p, const Vector3d& position,
                           const Vector3d& velocity, const Vector3d& s, const Vector3d& v_l) {
  StateVector x = StateVector::Zero();
  x.segment<3>(SlungLoadState::kPosition) = position;
  x.segment<3>(SlungLoadState::kVelocity) = velocity;
  x.segment<3>(SlungLoadState::kCableDirection) = s;
  x.segment<3>(SlungLoadState::kCableRate) = (v_l - velocity) / p.cable_length;
  x[SlungLoadState::kQuaternion] = 1.0;
  return x;
}

Vector3d PayloadVelocity(const SlungLoadParameters& p, const StateVector& x) {
  return x.segment<3>(SlungLoadState::kVelocity) +
         p.cable_length * x.segment<3>(SlungLoadState::kCableRate);
}

// A plant alone with constant inputs, started slack in state x.
struct SlackRig {
  SlackRig(const SlungLoadParameters& p, const StateVector& x, double thrust,
           const SimulatorConfig& config)
      : plant(p, VectorXd(x)) {
    simulator = std::make_unique<Simulator>(plant, nullptr, config);
    Context& c = simulator->get_mutable_context();
    c.SetContinuousState(VectorXd(x));  // the constructor would put the payload on the sphere
    c.get_mutable_discrete_state()[Plant::kMode] = static_cast<double>(Plant::CableMode::kSlack);
    plant.thrust_input().FixValue(&c, VectorXd::Constant(1, thrust));
    plant.torque_input().FixValue(&c, VectorXd::Zero(3));
    plant.force_quadrotor_input().FixValue(&c, VectorXd::Zero(3));
    plant.force_payload_input().FixValue(&c, VectorXd::Zero(3));
  }
  Plant plant;
  std::unique_ptr<Simulator> simulator;
};

SimulatorConfig Rk4() {
  SimulatorConfig config;
  config.integrator = SimulatorConfig::Integrator::kRungeKutta4;
  config.rk4_step_size = 1e-3;
  return config;
}

TEST(HybridCableTest, SlackPayloadFollowsTheBallisticParabolaAndTheVehicleFliesFree) {
  // Both solutions are quadratic in t, which RK4 integrates exactly (up to rounding).
  const SlungLoadParameters p;
  const Vector3d p0(0.1, -0.2, 5.0), v0(1.0, 0.0, 0.5), s0(0.2, 0.1, -0.6), vl0(0.4, 0.3, 1.5);
  const double thrust = 0.8 * p.quadrotor_mass * p.gravity;
  SlackRig rig(p, MakeSlackState(p, p0, v0, s0, vl0), thrust, Rk4());
  const double t = 0.3;
  rig.simulator->AdvanceTo(t);
  const Context& c = rig.simulator->get_context();
  ASSERT_EQ(rig.plant.mode(c), Plant::CableMode::kSlack);
  EXPECT_TRUE(rig.simulator->witness_events().empty());
  const Vector3d e3 = Vector3d::UnitZ();
  const Vector3d payload = p0 + p.cable_length * s0 + vl0 * t - 0.5 * p.gravity * t * t * e3;
  const Vector3d a_q = (thrust / p.quadrotor_mass - p.gravity) * e3;
  const Vector3d vehicle = p0 + v0 * t + 0.5 * a_q * t * t;
  const VectorXd& out = rig.plant.payload_output().Eval(c);
  EXPECT_LT((out.head<3>() - payload).norm(), 1e-9);
  EXPECT_LT((out.tail<3>() - (vl0 - p.gravity * t * e3)).norm(), 1e-9);
  EXPECT_LT((c.get_continuous_state().head<3>() - vehicle).norm(), 1e-9);
  EXPECT_EQ(rig.plant.tension_output().Eval(c)[0], 0.0);
  EXPECT_LT((rig.plant.acceleration_output().Eval(c) - a_q).norm(), 1e-12);
}

TEST(HybridCableTest, ImpactConservesMomentumAndDissipatesTheClosedFormEnergy) {
  SlungLoadParameters p;
  p.payload_mass = 0.7;
  const double mq = p.quadrotor_mass, mp = p.payload_mass, mu = mq * mp / (mq + mp);
  const Vector3d s = Vector3d(0.3, -0.4, -0.8).normalized();
  const StateVector before =
      MakeSlackState(p, Vector3d(0, 0, 3), Vector3d(0.5, 0.2, -0.1), s, Vector3d(1, -1.5, -2));
  const Vector3d v_rel = PayloadVelocity(p, before) - before.segment<3>(3);
  const double v_r = s.dot(v_rel);
  ASSERT_GT(v_r, 0.0);
  for (double e : {0.0, 0.3, 1.0}) {
    StateVector after = before;
    const HybridCable::Impact impact = HybridCable::ApplyImpact(p, e, &after);
    const Vector3d momentum_before = mq * before.segment<3>(3) + mp * PayloadVelocity(p, before);
    const Vector3d momentum_after = mq * after.segment<3>(3) + mp * PayloadVelocity(p, after);
    EXPECT_LT((momentum_after - momentum_before).norm(), 1e-14 * momentum_before.norm());
    const double loss = SlungLoadDynamics::MechanicalEnergy(p, before) -
                        SlungLoadDynamics::MechanicalEnergy(p, after);
    EXPECT_NEAR(loss, 0.5 * mu * (1 - e * e) * v_r * v_r, 1e-13) << "e = " << e;
    EXPECT_NEAR(impact.dissipated_energy, loss, 1e-13);
    const Vector3d v_rel_after = PayloadVelocity(p, after) - after.segment<3>(3);
    EXPECT_NEAR(s.dot(v_rel_after), -e * v_r, 1e-14) << "e = " << e;
    // The impulse is radial: the tangential relative velocity is untouched.
    EXPECT_LT(((v_rel_after - s.dot(v_rel_after) * s) - (v_rel - v_r * s)).norm(), 1e-14);
  }
}

// An independent model: two point masses joined by a unilateral spring–damper cable
// (tension k (d − L) + c ḋ when positive and d > L, else 0), the vehicle pushed by a thrust
// along +z. State [p_q, v_q, p_l, v_l]. With critical damping of the radial mode, c = 2√(kμ),
// the stretch during a snatch is x(t) = v_r t e^{−ωt}; the tension k x + c ẋ reaches zero at
// ωt = 2, where ẋ = −v_r e^{−2}: the contact has restitution e^{−2} whatever k is, and its
// duration (2/ω) shrinks as k grows.
class ElasticCable final : public LeafSystem {
 public:
  ElasticCable(const SlungLoadParameters& p, double stiffness, double thrust, const VectorXd& x0)
      : LeafSystem("elastic"), p_(p), k_(stiffness), thrust_(thrust) {
    const double mu = p.quadrotor_mass * p.payload_mass / (p.quadrotor_mass + p.payload_mass);
    c_ = 2.0 * std::sqrt(k_ * mu);
    DeclareContinuousState(x0);
  }

 private:
  void DoCalcTimeDerivatives(const Context& ctx, Eigen::Ref<VectorXd> d) const override {
    const auto x = ctx.get_continuous_state();
    const Vector3d r = x.segment<3>(6) - x.segment<3>(0);
    const Vector3d w = x.segment<3>(9) - x.segment<3>(3);
    const double dist = r.norm();
    const Vector3d n = r / dist;
    const double tension =
        dist > p_.cable_length ? std::max(0.0, k_ * (dist - p_.cable_length) + c_ * n.dot(w)) : 0.0;
    const Vector3d g = -p_.gravity * Vector3d::UnitZ();
    d.segment<3>(0) = x.segment<3>(3);
    d.segment<3>(3) = (thrust_ * Vector3d::UnitZ() + tension * n) / p_.quadrotor_mass + g;
    d.segment<3>(6) = x.segment<3>(9);
    d.segment<3>(9) = -tension * n / p_.payload_mass + g;
  }
  SlungLoadParameters p_;
  double k_, c_, thrust_;
};

TEST(HybridCableTest, StiffElasticCableConvergesToTheHybridModel) {
  // The payload is thrown down and sideways from inside the cable's reach; the snatch and the
  // swing after it, with a hovering thrust, are compared at t = 1 s.
  SlungLoadParameters p;
  p.cable_restitution = std::exp(-2.0);
  const double thrust = (p.quadrotor_mass + p.payload_mass) * p.gravity;
  const Vector3d p0(0, 0, 10), v0(0, 0, 0), s0(0.3, 0.0, -0.6), vl0(0.5, 0.2, -2.0);
  const double horizon = 1.0;
  SimulatorConfig tight;
  tight.relative_tolerance = 1e-10;
  tight.absolute_tolerance = 1e-10;
  SlackRig rig(p, MakeSlackState(p, p0, v0, s0, vl0), thrust, tight);
  rig.simulator->AdvanceTo(horizon);
  const Context& hc = rig.simulator->get_context();
  ASSERT_GE(rig.plant.impacts(hc), 1);
  ASSERT_EQ(rig.plant.mode(hc), Plant::CableMode::kTaut);  // rebounds die out, then captured
  const Vector3d hybrid_payload = rig.plant.payload_output().Eval(hc).head<3>();
  const Vector3d hybrid_vehicle = hc.get_continuous_state().head<3>();

  std::vector<double> errors;
  for (double k : {1e3, 1e4, 1e5, 1e6, 1e7}) {
    VectorXd x0(12);
    x0 << p0, v0, p0 + p.cable_length * s0, vl0;
    ElasticCable cable(p, k, thrust, x0);
    Simulator sim(cable, nullptr, tight);
    sim.AdvanceTo(horizon);
    const auto x = sim.get_context().get_continuous_state();
    errors.push_back(std::max((x.segment<3>(6) - hybrid_payload).norm(),
                              (x.segment<3>(0) - hybrid_vehicle).norm()));
  }
  // The contact lasts ~1/√k, and so does the error: each decade of k divides it by ~3.
  for (size_t i = 1; i < errors.size(); ++i) {
    EXPECT_LT(errors[i], 0.5 * errors[i - 1]) << "k index " << i;
  }
  EXPECT_LT(errors.back(), 1e-4);
}

TEST(HybridCableTest, SnatchRecordsTheImpactEnergyAndTightensTheCable) {
  // Payload 0.5 L straight below, moving down 1.5 m/s relative to the vehicle, whose thrust
  // f = m_q g/2 makes the relative acceleration a = f/m_q downwards: contact when
  // 1.5 t + a t²/2 = 0.5 L, at radial speed v_r = 1.5 + a t. The inelastic snatch takes out
  // ½ μ v_r², and the cable then pulls (T = m_p f/(m_q + m_p) > 0), so it stays taut.
  SlungLoadParameters p;
  const double mu = p.quadrotor_mass * p.payload_mass / (p.quadrotor_mass + p.payload_mass);
  const double thrust = 0.5 * p.quadrotor_mass * p.gravity, a = thrust / p.quadrotor_mass;
  const Vector3d p0(0, 0, 10), v0(0, 0, 0), vl0(0, 0, -1.5), s0(0, 0, -0.5);
  SlackRig rig(p, MakeSlackState(p, p0, v0, s0, vl0), thrust, Rk4());
  rig.simulator->AdvanceTo(0.5);
  const Context& c = rig.simulator->get_context();
  const double t_contact = (-1.5 + std::sqrt(1.5 * 1.5 + 2 * a * 0.5)) / a;
  const double v_r = 1.5 + a * t_contact;
  ASSERT_EQ(rig.simulator->witness_events().size(), 1u);
  EXPECT_EQ(rig.simulator->witness_events()[0].description, "plant: cable tightens");
  EXPECT_NEAR(rig.simulator->witness_events()[0].time, t_contact, 1e-9);
  EXPECT_EQ(rig.plant.impacts(c), 1);
  EXPECT_NEAR(rig.plant.dissipated_energy(c), 0.5 * mu * v_r * v_r, 1e-9);
  EXPECT_EQ(rig.plant.mode(c), Plant::CableMode::kTaut);
  EXPECT_NEAR(rig.plant.tension_output().Eval(c)[0],
              p.payload_mass * thrust / (p.quadrotor_mass + p.payload_mass), 1e-9);
}

// A plant with its payload on the ground at height 0, straight below the vehicle at height h,
// the thrust from `thrust` (a constant or a ramp f0 + k t).
class RampSource final : public LeafSystem {
 public:
  RampSource(double f0, double slope) : LeafSystem("ramp"), f0_(f0), slope_(slope) {
    DeclareVectorOutputPort("y", 1, &RampSource::Calc, DirectFeedthrough::kNo);
  }

 private:
  void Calc(const Context& c, VectorXd* y) const { (*y)[0] = f0_ + slope_ * c.get_time(); }
  double f0_, slope_;
};

struct GroundRig {
  GroundRig(const SlungLoadParameters& p, double h, double f0, double slope,
            const SimulatorConfig& config) {
    DiagramBuilder builder;
    plant = builder.AddSystem<Plant>(
        p, Plant::MakeGroundState(Vector3d(0.3, -0.2, h), Vector3d::Zero(), p.cable_length, 0.0),
        "plant", true);
    auto* ramp = builder.AddSystem<RampSource>(f0, slope);
    builder.Connect(ramp->GetOutputPort("y"), plant->thrust_input());
    builder.ExportInput(plant->torque_input(), "torque");
    builder.ExportInput(plant->force_quadrotor_input(), "force_quadrotor");
    builder.ExportInput(plant->force_payload_input(), "force_payload");
    diagram = builder.Build("ground");
    simulator = std::make_unique<Simulator>(*diagram, nullptr, config);
    Context& c = simulator->get_mutable_context();
    for (int i = 0; i < 3; ++i) diagram->get_input_port(i).FixValue(&c, VectorXd::Zero(3));
  }
  const Context& context() const {
    return diagram->GetSubsystemContext(*plant, simulator->get_context());
  }
  Context& mutable_context() {
    return diagram->GetMutableSubsystemContext(*plant, &simulator->get_mutable_context());
  }
  Plant* plant = nullptr;
  std::unique_ptr<Diagram> diagram;
  std::unique_ptr<Simulator> simulator;
};

SlungLoadParameters WithGround(SlungLoadParameters p) {
  p.ground_height = 0.0;
  return p;
}

TEST(HybridCableTest, PayloadOnTheGroundStaysWhileTheVehicleFliesFreeThenIsSnatchedOff) {
  // Constant thrust f > m_q g: the vehicle rises from height h at a = f/m_q − g while the
  // payload stays put; the cable reaches its length when a t²/2 = L − h, at v = a t. The
  // inelastic snatch of a vertical cable lifts the payload: momentum m_q v is shared,
  // v' = m_q v/(m_q + m_p), and ½ μ v² is dissipated.
  const SlungLoadParameters p = WithGround({});
  const double mq = p.quadrotor_mass, mp = p.payload_mass, mu = mq * mp / (mq + mp);
  const double h = 0.4, thrust = 1.3 * mq * p.gravity, a = thrust / mq - p.gravity;
  GroundRig rig(p, h, thrust, 0.0, Rk4());
  EXPECT_EQ(rig.plant->mode(rig.context()), Plant::CableMode::kOnGroundSlack);
  EXPECT_EQ(rig.plant->cable_taut_output().Eval(rig.context())[0], 0.0);
  const double t_contact = std::sqrt(2.0 * (p.cable_length - h) / a);
  rig.simulator->AdvanceTo(0.9 * t_contact);
  {
    const Context& c = rig.context();
    const VectorXd payload = rig.plant->payload_output().Eval(c);
    EXPECT_LT((payload.head<3>() - Vector3d(0.3, -0.2, 0.0)).norm(), 1e-9);
    EXPECT_LT(payload.tail<3>().norm(), 1e-9);
    const double t = c.get_time();
    EXPECT_NEAR(c.get_continuous_state()[2], h + 0.5 * a * t * t, 1e-9);
    EXPECT_EQ(rig.plant->tension_output().Eval(c)[0], 0.0);
  }
  rig.simulator->AdvanceTo(t_contact + 1e-3);
  const auto& events = rig.simulator->witness_events();
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].description, "plant: cable tightens");
  EXPECT_NEAR(events[0].time, t_contact, 1e-9);
  const Context& c = rig.context();
  EXPECT_EQ(rig.plant->mode(c), Plant::CableMode::kTaut);
  EXPECT_EQ(rig.plant->cable_taut_output().Eval(c)[0], 1.0);
  const double v = a * t_contact;
  EXPECT_NEAR(rig.plant->dissipated_energy(c), 0.5 * mu * v * v, 1e-9);
  // 1 ms after the snatch both bodies move together at v' plus what the thrust added.
  const double v_after = mq * v / (mq + mp) + 1e-3 * (thrust / (mq + mp) - p.gravity);
  EXPECT_NEAR(c.get_continuous_state()[5], v_after, 1e-9);
  EXPECT_NEAR(rig.plant->payload_output().Eval(c)[5], v_after, 1e-9);
}

TEST(HybridCableTest, TautOnTheGroundTheTetherHoldsUntilTheNormalForceVanishes) {
  // Vehicle exactly L above the payload, at rest, taut; thrust f0 + k t. On the tether the
  // vehicle cannot move (T = f − m_q g balances it), the normal force is
  // N = m_p g − (f − m_q g) and vanishes at t* = ((m_q + m_p) g − f0)/k; after lift-off the
  // tension of the free pendulum, m_p f/(m_q + m_p), starts from the same m_p g.
  const SlungLoadParameters p = WithGround({});
  const double mq = p.quadrotor_mass, mp = p.payload_mass;
  const double f0 = 1.1 * mq * p.gravity, k = 2.0;
  GroundRig rig(p, 0.5, f0, k, Rk4());
  {
    Context& c = rig.mutable_context();
    VectorXd x = c.get_continuous_state();
    x.segment<3>(SlungLoadState::kCableDirection) = -Vector3d::UnitZ();
    x[2] = p.cable_length;
    c.SetContinuousState(x);
    c.get_mutable_discrete_state()[Plant::kMode] = 0.0;
  }
  EXPECT_EQ(rig.plant->mode(rig.context()), Plant::CableMode::kOnGroundTaut);
  const double t_star = ((mq + mp) * p.gravity - f0) / k;
  rig.simulator->AdvanceTo(0.5 * t_star);
  EXPECT_NEAR(rig.plant->tension_output().Eval(rig.context())[0],
              f0 + k * 0.5 * t_star - mq * p.gravity, 1e-9);
  EXPECT_LT(rig.context().get_continuous_state().segment<3>(3).norm(), 1e-9);
  rig.simulator->AdvanceTo(t_star + 1e-3);
  const auto& events = rig.simulator->witness_events();
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].description, "plant: payload lifts off");
  EXPECT_NEAR(events[0].time, t_star, 1e-9);
  EXPECT_EQ(rig.plant->mode(rig.context()), Plant::CableMode::kTaut);
  EXPECT_NEAR(rig.plant->tension_output().Eval(rig.context())[0],
              mp * (f0 + k * (t_star + 1e-3)) / (mq + mp), 1e-9);
  EXPECT_EQ(rig.plant->impacts(rig.context()), 0);
}

TEST(HybridCableTest, GroundHoldsThePayloadAgainstASidewaysPull) {
  // The model's friction assumption (docs/model.md): on the ground the payload stays put
  // whatever the tether's horizontal pull. The vehicle, 30° off the vertical above the
  // payload, is pushed away from it sideways (2 N): the tether pulls the payload with a
  // horizontal force T sin θ > 0, yet its position and velocity do not change while the
  // vehicle swings on the tether's sphere about it.
  const SlungLoadParameters p = WithGround({});
  const double theta = M_PI / 6.0;
  GroundRig rig(p, 0.5, 1.05 * p.quadrotor_mass * p.gravity, 0.0, Rk4());
  Vector3d payload;
  {
    Context& c = rig.mutable_context();
    VectorXd x = c.get_continuous_state();
    payload = x.segment<3>(0) + p.cable_length * x.segment<3>(SlungLoadState::kCableDirection);
    const Vector3d n(-std::sin(theta), 0.0, -std::cos(theta));
    x.segment<3>(SlungLoadState::kCableDirection) = n;
    x.segment<3>(0) = payload - p.cable_length * n;
    c.SetContinuousState(x);
    c.get_mutable_discrete_state()[Plant::kMode] = 0.0;
    rig.diagram->get_input_port(1).FixValue(&rig.simulator->get_mutable_context(),
                                            Vector3d(2.0, 0.0, 0.0));
  }
  double max_pull = 0.0;
  for (int k = 1; k <= 30; ++k) {
    rig.simulator->AdvanceTo(0.01 * k);
    const Context& c = rig.context();
    ASSERT_EQ(rig.plant->mode(c), Plant::CableMode::kOnGroundTaut) << "t = " << 0.01 * k;
    const VectorXd& l = rig.plant->payload_output().Eval(c);
    EXPECT_LT((l.head<3>() - payload).norm(), 1e-12);
    EXPECT_LT(l.tail<3>().norm(), 1e-12);
    const VectorXd& state = rig.plant->state_output().Eval(c);
    EXPECT_NEAR((payload - state.head<3>()).norm(), p.cable_length, 1e-9);
    const Vector3d n = state.segment<3>(SlungLoadState::kCableDirection);
    max_pull = std::max(max_pull, rig.plant->tension_output().Eval(c)[0] * n.head<2>().norm());
  }
  EXPECT_GT(max_pull, 0.5);
}

TEST(HybridCableTest, SlackPayloadLandsAndStaysOnTheGround) {
  // The payload falls freely from 0.3 m beside a hovering vehicle at 0.5 m: it lands at
  // t = √(0.6/g) at g t, loses ½ m_p (g t)², then rests while the vehicle hovers on.
  const SlungLoadParameters p = WithGround({});
  const Vector3d p0(0, 0, 0.5), s0(0.2, 0, -0.2);
  SlackRig rig(p, MakeSlackState(p, p0, Vector3d::Zero(), s0, Vector3d::Zero()),
               p.quadrotor_mass * p.gravity, Rk4());
  const double t_land = std::sqrt(0.6 / p.gravity);
  rig.simulator->AdvanceTo(t_land + 0.2);
  const auto& events = rig.simulator->witness_events();
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].description, "plant: payload lands");
  EXPECT_NEAR(events[0].time, t_land, 1e-9);
  const Context& c = rig.simulator->get_context();
  EXPECT_EQ(rig.plant.mode(c), Plant::CableMode::kOnGroundSlack);
  const double v = p.gravity * t_land;
  EXPECT_NEAR(rig.plant.dissipated_energy(c), 0.5 * p.payload_mass * v * v, 1e-9);
  const VectorXd payload = rig.plant.payload_output().Eval(c);
  EXPECT_LT((payload.head<3>() - Vector3d(0.2, 0, 0)).norm(), 1e-9);
  EXPECT_LT(payload.tail<3>().norm(), 1e-9);
  EXPECT_LT((c.get_continuous_state().head<3>() - p0).norm(), 1e-9);
}

TEST(HybridCableTest, GroundStateAndParametersAreValidated) {
  SlungLoadParameters p = WithGround({});
  EXPECT_THROW(Plant::MakeGroundState(Vector3d(0, 0, -0.1), Vector3d::Zero(), 1.0, 0.0),
               std::invalid_argument);
  EXPECT_THROW(Plant::MakeGroundState(Vector3d(0, 0, 1.0), Vector3d::Zero(), 1.0, 0.0),
               std::invalid_argument);
  const VectorXd x = Plant::MakeGroundState(Vector3d(0, 0, 0.5), Vector3d::Zero(), 1.0, 0.0);
  EXPECT_THROW(Plant(SlungLoadParameters{}, x, "plant", true), std::invalid_argument);  // no ground
  p.ground_height = 0.2;  // the payload is not at the ground's height
  EXPECT_THROW(Plant(p, x, "plant", true), std::invalid_argument);
  p.ground_height = std::nan("");
  EXPECT_THROW(p.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace slung
