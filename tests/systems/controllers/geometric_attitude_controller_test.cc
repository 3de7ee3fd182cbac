#include "systems/controllers/geometric_attitude_controller.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "systems/framework/diagram_builder.h"
#include "systems/math/so3.h"
#include "systems/plant/slung_load_state.h"
#include "systems/simulation/simulator.h"

namespace slung {
namespace {

constexpr double kPi = 3.14159265358979323846;
const Eigen::Vector3d kInertia(11.9e-3, 11.9e-3, 20.8e-3);

// A free rigid body (written here, independent of the plant): q̇ = ½ q ⊗ (0, Ω),
// J Ω̇ = τ − Ω × JΩ. Output "state" is a SlungLoadState vector with only the attitude filled.
class RigidBody final : public LeafSystem {
 public:
  RigidBody(const Eigen::Vector4d& q0, const Eigen::Vector3d& omega0) : LeafSystem("body") {
    Eigen::VectorXd x0(7);
    x0 << q0, omega0;
    DeclareContinuousState(x0);
    DeclareVectorInputPort("torque", 3);
    DeclareVectorOutputPort("state", SlungLoadState::kSize, &RigidBody::CalcState,
                            DirectFeedthrough::kNo);
  }

 private:
  void DoCalcTimeDerivatives(const Context& context,
                             Eigen::Ref<Eigen::VectorXd> xdot) const override {
    const auto x = context.get_continuous_state();
    const Eigen::Vector4d q = x.head<4>();
    const Eigen::Vector3d w = x.tail<3>();
    const Eigen::Vector3d tau = get_input_port(0).Eval(context);
    xdot.head<4>() = 0.5 * QuaternionProduct(q, Eigen::Vector4d(0, w.x(), w.y(), w.z()));
    xdot.tail<3>() = (tau - w.cross(kInertia.cwiseProduct(w))).cwiseQuotient(kInertia);
  }
  void CalcState(const Context& context, Eigen::VectorXd* out) const {
    const auto x = context.get_continuous_state();
    out->setZero();
    (*out)(SlungLoadState::kCableDirection + 2) = -1.0;
    out->segment<4>(SlungLoadState::kQuaternion) = x.head<4>().normalized();
    out->segment<3>(SlungLoadState::kAngularVelocity) = x.tail<3>();
  }
};

// Desired attitude R_d(t) = R0 exp(t Ω̂_d) with constant Ω_d; outputs R_d and (Ω_d, 0).
class SpinningReference final : public LeafSystem {
 public:
  SpinningReference(const Eigen::Matrix3d& r0, const Eigen::Vector3d& omega_d)
      : LeafSystem("reference"), r0_(r0), omega_d_(omega_d) {
    DeclareVectorOutputPort("desired_attitude", 9, &SpinningReference::CalcAttitude,
                            DirectFeedthrough::kNo);
    DeclareVectorOutputPort("desired_rates", 6, &SpinningReference::CalcRates,
                            DirectFeedthrough::kNo);
  }
  Eigen::Matrix3d At(double t) const { return r0_ * ExpSO3(t * omega_d_); }

 private:
  void CalcAttitude(const Context& c, Eigen::VectorXd* out) const {
    Eigen::Map<Eigen::Matrix3d>(out->data()) = At(c.get_time());
  }
  void CalcRates(const Context&, Eigen::VectorXd* out) const { *out << omega_d_, 0.0, 0.0, 0.0; }
  Eigen::Matrix3d r0_;
  Eigen::Vector3d omega_d_;
};

struct Loop {
  std::unique_ptr<Diagram> diagram;
  const RigidBody* body;
  const GeometricAttitudeController* controller;
};

// Body + controller; R_d is the diagram's input 0.
Loop MakeRegulationLoop(const Eigen::Matrix3d& r0, const Eigen::Vector3d& omega0) {
  DiagramBuilder b;
  auto* body = b.AddSystem<RigidBody>(RotationToQuaternion(r0), omega0);
  auto* ctrl = b.AddSystem<GeometricAttitudeController>();
  b.Connect(body->GetOutputPort("state"), ctrl->GetInputPort("state"));
  b.Connect(ctrl->GetOutputPort("torque"), body->GetInputPort("torque"));
  b.ExportInput(ctrl->GetInputPort("desired_attitude"), "rd");
  return Loop{b.Build(), body, ctrl};
}

struct Result {
  double final_angle;
  double final_rate;
  double max_lyapunov_increase;
  bool finite;
};

// Simulates the regulation loop to R_d for `horizon` seconds; tracks V = ½ΩᵀJΩ + ½ k_R θ²
// (θ = angle of Rᵀ R_d), which the design makes non-increasing.
Result Regulate(const Eigen::Matrix3d& r0, const Eigen::Vector3d& omega0, const Eigen::Matrix3d& rd,
                double horizon) {
  Loop loop = MakeRegulationLoop(r0, omega0);
  auto context = loop.diagram->CreateDefaultContext();
  Eigen::Map<const Eigen::VectorXd> rd_vec(rd.data(), 9);
  loop.diagram->get_input_port(0).FixValue(context.get(), rd_vec);
  SimulatorConfig config;
  config.relative_tolerance = 1e-10;
  config.absolute_tolerance = 1e-12;
  Simulator sim(*loop.diagram, std::move(context), config);
  const double kr = loop.controller->gains().kr.x();
  EXPECT_EQ(loop.controller->gains().kr, Eigen::Vector3d::Constant(kr));  // scalar K_R design
  Result result{0, 0, 0, true};
  double last_v = std::numeric_limits<double>::infinity();
  auto lyapunov = [&](const Context& root) {
    const Context& bc = loop.diagram->GetSubsystemContext(*loop.body, root);
    const auto x = bc.get_continuous_state();
    const Eigen::Vector3d w = x.tail<3>();
    const Eigen::Matrix3d r = QuaternionToRotation(x.head<4>());
    const double theta = RotationAngle(r.transpose() * rd);
    result.finite = result.finite && x.allFinite();
    return 0.5 * w.dot(kInertia.cwiseProduct(w)) + 0.5 * kr * theta * theta;
  };
  sim.set_monitor([&](const Context& root) {
    const double v = lyapunov(root);
    if (std::isfinite(last_v)) {
      result.max_lyapunov_increase = std::max(result.max_lyapunov_increase, v - last_v);
    }
    last_v = v;
  });
  sim.Initialize();
  sim.AdvanceTo(horizon);
  const auto x =
      loop.diagram->GetSubsystemContext(*loop.body, sim.get_context()).get_continuous_state();
  result.final_angle = RotationAngle(QuaternionToRotation(x.head<4>()).transpose() * rd);
  result.final_rate = x.tail<3>().norm();
  return result;
}

TEST(AttitudeGainsTest, DefaultDesign) {
  const AttitudeGains g = AttitudeGains::FromBandwidth(kInertia, 30.0, 0.9);
  // Linearised roll axis: J θ̈ + K_Ω θ̇ + K_R θ = 0 → ω_n² = K_R/J, 2ζω_n = K_Ω/J.
  for (int i = 0; i < 3; ++i) {
    const double wn = std::sqrt(g.kr(i) / kInertia(i));
    EXPECT_NEAR(g.komega(i) / kInertia(i) / (2 * wn), 0.9, 1e-12);
  }
  EXPECT_NEAR(std::sqrt(g.kr.x() / kInertia.x()), 30.0, 1e-12);
  EXPECT_NEAR(std::sqrt(g.kr.z() / kInertia.z()), 30.0 * std::sqrt(11.9 / 20.8), 1e-12);
}

TEST(GeometricAttitudeControllerTest, TorqueAtZeroErrorIsGyroscopicOnly) {
  const AttitudeGains g = AttitudeGains::FromBandwidth(kInertia);
  const Eigen::Matrix3d r = ExpSO3(Eigen::Vector3d(0.3, -1.0, 2.0));
  const Eigen::Vector3d w(0.4, -0.2, 1.0);
  // R = R_d and Ω = R_eΩ_d = Ω_d, Ω̇_d = 0: only Ω×JΩ − JΩ̂Ω = Ω×JΩ remains (Ω̂Ω = 0).
  const Eigen::Vector3d tau =
      GeometricAttitudeController::ComputeTorque(g, kInertia, r, w, r, w, Eigen::Vector3d::Zero());
  EXPECT_LT((tau - w.cross(kInertia.cwiseProduct(w))).norm(), 1e-15);
  // A small rotation error about body x gives a restoring torque about +x (toward R_d).
  const Eigen::Matrix3d rd = r * ExpSO3(Eigen::Vector3d(1e-3, 0, 0));
  const Eigen::Vector3d tau2 =
      GeometricAttitudeController::ComputeTorque(g, kInertia, r, Eigen::Vector3d::Zero(), rd,
                                                 Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  EXPECT_NEAR(tau2.x(), g.kr.x() * 1e-3, 1e-12);
  EXPECT_NEAR(tau2.tail<2>().norm(), 0.0, 1e-15);
}

TEST(GeometricAttitudeControllerTest, PortsAndFeedthrough) {
  GeometricAttitudeController c;
  EXPECT_EQ(c.num_input_ports(), 2);
  EXPECT_EQ(c.GetInputPort("state").size(), 19);
  EXPECT_EQ(c.GetInputPort("desired_attitude").size(), 9);
  EXPECT_TRUE(c.GetOutputPort("torque").direct_feedthrough());
  GeometricAttitudeControllerOptions o;
  o.desired_rates_input = true;
  GeometricAttitudeController c2(o);
  EXPECT_EQ(c2.GetInputPort("desired_rates").size(), 6);
}

TEST(GeometricAttitudeControllerTest, Recovers170DegreeErrors) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 6; ++trial) {
    const Eigen::Vector3d axis = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
    const Eigen::Matrix3d rd = ExpSO3(Eigen::Vector3d(n(rng), n(rng), n(rng)));
    const Eigen::Matrix3d r0 = rd * ExpSO3(170.0 * kPi / 180.0 * axis);
    const Eigen::Vector3d omega0 = 0.5 * Eigen::Vector3d(n(rng), n(rng), n(rng));
    const Result res = Regulate(r0, omega0, rd, 3.0);
    EXPECT_TRUE(res.finite);
    EXPECT_LT(res.final_angle, 1e-6) << trial;
    EXPECT_LT(res.final_rate, 1e-5) << trial;
    // V̇ = −ΩᵀK_ΩΩ ≤ 0 (up to integration error).
    EXPECT_LT(res.max_lyapunov_increase, 1e-7) << trial;
  }
}

TEST(GeometricAttitudeControllerTest, ConvergesFromExactly180Degrees) {
  const Eigen::Vector3d axes[] = {{1, 0, 0}, {0, 0, 1}, Eigen::Vector3d(1, -1, 1).normalized()};
  for (const Eigen::Vector3d& axis : axes) {
    // 2nnᵀ − I: a π rotation, from rest, where the log's axis sign is decided by rounding.
    const Eigen::Matrix3d r0 = 2.0 * axis * axis.transpose() - Eigen::Matrix3d::Identity();
    const Result res = Regulate(r0, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(), 3.0);
    EXPECT_TRUE(res.finite);
    EXPECT_LT(res.final_angle, 1e-6);
    EXPECT_LT(res.final_rate, 1e-5);
    EXPECT_LT(res.max_lyapunov_increase, 1e-7);
  }
}

// With the desired-rate feedforward, a spinning reference started on the manifold is tracked
// exactly (J ė_Ω = −K_R e_R − K_Ω e_Ω with zero initial error); started off it, the error
// decays. Without feedforward (Ω_d = 0 assumed), the same reference leaves a tracking error.
TEST(GeometricAttitudeControllerTest, TracksSpinningReferenceWithFeedforward) {
  const Eigen::Matrix3d r0 = ExpSO3(Eigen::Vector3d(0.2, 0.5, -0.3));
  const Eigen::Vector3d omega_d(0.8, -0.5, 1.5);
  for (bool feedforward : {true, false}) {
    for (double offset : {0.0, 0.5}) {
      DiagramBuilder b;
      const Eigen::Matrix3d start = r0 * ExpSO3(Eigen::Vector3d(offset, 0, 0));
      auto* body =
          b.AddSystem<RigidBody>(RotationToQuaternion(start), feedforward ? omega_d : omega_d);
      GeometricAttitudeControllerOptions o;
      o.desired_rates_input = feedforward;
      auto* ctrl = b.AddSystem<GeometricAttitudeController>(o);
      auto* ref = b.AddSystem<SpinningReference>(r0, omega_d);
      b.Connect(body->GetOutputPort("state"), ctrl->GetInputPort("state"));
      b.Connect(ctrl->GetOutputPort("torque"), body->GetInputPort("torque"));
      b.Connect(ref->GetOutputPort("desired_attitude"), ctrl->GetInputPort("desired_attitude"));
      if (feedforward) {
        b.Connect(ref->GetOutputPort("desired_rates"), ctrl->GetInputPort("desired_rates"));
      }
      auto diagram = b.Build();
      SimulatorConfig config;
      config.relative_tolerance = 1e-11;
      config.absolute_tolerance = 1e-13;
      Simulator sim(*diagram, nullptr, config);
      double max_error = 0.0;
      sim.set_monitor([&](const Context& root) {
        const auto x = diagram->GetSubsystemContext(*body, root).get_continuous_state();
        const Eigen::Matrix3d r = QuaternionToRotation(x.head<4>());
        if (root.get_time() > 2.0) {
          max_error = std::max(max_error, RotationAngle(r.transpose() * ref->At(root.get_time())));
        }
      });
      sim.Initialize();
      sim.AdvanceTo(4.0);
      if (feedforward) {
        EXPECT_LT(max_error, offset == 0.0 ? 1e-8 : 1e-4) << offset;
      } else {
        EXPECT_GT(max_error, 1e-3) << offset;
      }
    }
  }
}

}  // namespace
}  // namespace slung
