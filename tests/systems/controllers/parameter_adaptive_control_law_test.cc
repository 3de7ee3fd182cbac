#include "systems/controllers/parameter_adaptive_control_law.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "systems/controllers/paper_gain_schedule.h"
#include "systems/math/so3.h"
#include "systems/plant/slung_load_dynamics.h"

namespace slung {
namespace {

using StateVector = ParameterAdaptiveControlLaw::StateVector;

// Swing angles, rates and accelerations by differentiating β = asin n_x and
// α = atan2(−n_y, −n_z) directly (no p2/p3), given n, ṅ, n̈.
struct Angles {
  double alpha, beta, alpha_dot, beta_dot, alpha_ddot, beta_ddot;
};
Angles AnglesFromCable(const Eigen::Vector3d& n, const Eigen::Vector3d& nd,
                       const Eigen::Vector3d& ndd) {
  Angles a;
  a.beta = std::asin(n.x());
  a.alpha = std::atan2(-n.y(), -n.z());
  const double cb = std::cos(a.beta);
  a.beta_dot = nd.x() / cb;
  // ṅ_x = cβ β̇  ⇒  n̈_x = cβ β̈ − sβ β̇².
  a.beta_ddot = (ndd.x() + std::sin(a.beta) * a.beta_dot * a.beta_dot) / cb;
  const double num = n.z() * nd.y() - n.y() * nd.z();
  const double den = n.y() * n.y() + n.z() * n.z();
  a.alpha_dot = num / den;
  const double num_dot = n.z() * ndd.y() - n.y() * ndd.z();
  const double den_dot = 2.0 * (n.y() * nd.y() + n.z() * nd.z());
  a.alpha_ddot = (num_dot * den - num * den_dot) / (den * den);
  return a;
}

struct Case {
  StateVector x;
  ReferenceSample ref;
};

Case RandomCase(std::mt19937* rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto vec = [&](double s) { return Eigen::Vector3d(s * u(*rng), s * u(*rng), s * u(*rng)); };
  SlungLoadDynamics::SwingVector swing(1.2 * u(*rng), 1.2 * u(*rng), 2.0 * u(*rng), 2.0 * u(*rng));
  Case c;
  c.x = SlungLoadDynamics::MakeState(vec(2.0), vec(1.5), swing, QuaternionExp(vec(1.0)), vec(1.0));
  c.ref.position = vec(2.0);
  c.ref.velocity = vec(1.0);
  c.ref.acceleration = vec(1.0);
  return c;
}

// With m̂ = m_p and the attitude equal to R_d, the plant (an independent implementation of the
// Newton–Euler model) under the law's thrust must give exactly the paper's closed loop:
//   (53) ë_p = u_q + L[cβ p2, p3] u_L,
//   (54) γ̈ = u_L + ω_L + (1/L)[p2ᵀ/cβ; p3ᵀ](u_q − ω_q),
// with ω_q = m_p L|ṅ|²/M p1 − G − p̈_d, ω_L = [2α̇β̇ sβ/cβ, −sβ cβ α̇²] (corrected terms).
TEST(ParameterAdaptiveControlLawTest, ClosedLoopIsEquations53And54) {
  std::mt19937 rng(42);
  for (double mp : {0.3, 0.5, 1.0}) {
    SlungLoadParameters params;
    params.payload_mass = mp;
    const SlungLoadDynamics plant(params);
    ControllerModel model;  // m_q, L, g as the plant's
    ASSERT_EQ(model.quadrotor_mass, params.quadrotor_mass);
    const ParameterAdaptiveControlLaw law(model, PaperGainSchedule());
    const double L = params.cable_length;
    const double g = params.gravity;
    const double M = params.quadrotor_mass + mp;
    for (int trial = 0; trial < 300; ++trial) {
      Case c = RandomCase(&rng);
      PositionControlOutput out;
      law.Compute(c.x, c.ref, mp, &out);
      // R_d does not depend on the current attitude: rotate the vehicle onto it.
      c.x.segment<4>(SlungLoadState::kQuaternion) = RotationToQuaternion(out.desired_attitude);
      PositionControlOutput out2;
      law.Compute(c.x, c.ref, mp, &out2);
      ASSERT_LT((out2.desired_attitude - out.desired_attitude).norm(), 1e-15);

      SlungLoadInput u;
      u.thrust = out.thrust;
      SlungLoadEvaluation ev;
      plant.Evaluate(c.x, u, &ev);

      const Eigen::Vector3d n = c.x.segment<3>(SlungLoadState::kCableDirection);
      const Eigen::Vector3d nd = c.x.segment<3>(SlungLoadState::kCableRate);
      const Eigen::Vector3d ndd = ev.derivative.segment<3>(SlungLoadState::kCableRate);
      const Angles a = AnglesFromCable(n, nd, ndd);
      EXPECT_LT((out.swing - Eigen::Vector4d(a.alpha, a.beta, a.alpha_dot, a.beta_dot)).norm(),
                1e-12);

      const double ca = std::cos(a.alpha), sa = std::sin(a.alpha);
      const double cb = std::cos(a.beta), sb = std::sin(a.beta);
      const Eigen::Vector3d p2(0, ca, -sa);
      const Eigen::Vector3d p3(-cb, -sb * sa, -sb * ca);
      // u_q and u_L from the gains and errors, independently of the law.
      const PositionGains k = PaperGainSchedule().Evaluate(mp);
      const Eigen::Vector3d ep = c.x.segment<3>(0) - c.ref.position;
      const Eigen::Vector3d ev_ = c.x.segment<3>(3) - c.ref.velocity;
      const Eigen::Vector3d uq = -k.kpq.cwiseProduct(ep) - k.kdq.cwiseProduct(ev_);
      const Eigen::Vector2d ul(-k.kpl(0) * a.alpha - k.kdl(0) * a.alpha_dot,
                               -k.kpl(1) * a.beta - k.kdl(1) * a.beta_dot);
      EXPECT_LT((out.u_q - uq).norm(), 1e-12);
      EXPECT_LT((out.u_l - ul).norm(), 1e-12);

      const Eigen::Vector3d epdd = ev.quadrotor_acceleration - c.ref.acceleration;
      const Eigen::Vector3d expected53 = uq + L * (cb * p2 * ul(0) + p3 * ul(1));
      EXPECT_LT((epdd - expected53).norm(), 1e-10 * (1.0 + expected53.norm())) << trial;

      const double speed2 = cb * cb * a.alpha_dot * a.alpha_dot + a.beta_dot * a.beta_dot;
      const Eigen::Vector3d omega_q =
          mp * L * speed2 / M * n - Eigen::Vector3d(0, 0, g) - c.ref.acceleration;
      const Eigen::Vector2d omega_l(2 * a.alpha_dot * a.beta_dot * sb / cb,
                                    -sb * cb * a.alpha_dot * a.alpha_dot);
      const Eigen::Vector3d w = uq - omega_q;
      const Eigen::Vector2d expected54 =
          ul + omega_l + Eigen::Vector2d(p2.dot(w) / cb, p3.dot(w)) / L;
      const Eigen::Vector2d gamma_ddot(a.alpha_ddot, a.beta_ddot);
      EXPECT_LT((gamma_ddot - expected54).norm(), 1e-9 * (1.0 + expected54.norm())) << trial;
    }
  }
}

// At γ = 0, γ̇ = 0 and R = R_d but m̂ ≠ m_p, the vertical closed loop is
//   z̈ − z̈_d = (m_q + m̂)/(m_q + m_p) (g + z̈_d + u_q,z) − g − z̈_d,
// the model behind the estimator's sign (docs/controllers.md).
TEST(ParameterAdaptiveControlLawTest, VerticalLoopWithMassError) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  SlungLoadParameters params;
  params.payload_mass = 0.7;
  const SlungLoadDynamics plant(params);
  const ParameterAdaptiveControlLaw law(ControllerModel{}, PaperGainSchedule());
  for (int trial = 0; trial < 50; ++trial) {
    const double m_hat = 1.5 * (u(rng) + 1.0) / 2.0;
    StateVector x = SlungLoadDynamics::MakeState(Eigen::Vector3d(u(rng), u(rng), u(rng)),
                                                 Eigen::Vector3d(0, 0, u(rng)),
                                                 SlungLoadDynamics::SwingVector::Zero());
    ReferenceSample ref;
    ref.acceleration.z() = u(rng);
    PositionControlOutput out;
    law.Compute(x, ref, m_hat, &out);
    x.segment<4>(SlungLoadState::kQuaternion) = RotationToQuaternion(out.desired_attitude);
    SlungLoadInput in;
    in.thrust = out.thrust;
    SlungLoadEvaluation ev;
    plant.Evaluate(x, in, &ev);
    const double g = params.gravity;
    const double expected = (params.quadrotor_mass + m_hat) /
                                (params.quadrotor_mass + params.payload_mass) *
                                (g + ref.acceleration.z() + out.u_q.z()) -
                            g;
    EXPECT_NEAR(ev.quadrotor_acceleration.z(), expected, 1e-12);
  }
}

TEST(ParameterAdaptiveControlLawTest, HoverCommandsWeightAndLevelAttitude) {
  const ParameterAdaptiveControlLaw law(ControllerModel{}, PaperGainSchedule());
  const StateVector x = SlungLoadDynamics::MakeState(
      Eigen::Vector3d(1, 2, 3), Eigen::Vector3d::Zero(), SlungLoadDynamics::SwingVector::Zero());
  ReferenceSample ref;
  ref.position = Eigen::Vector3d(1, 2, 3);
  PositionControlOutput out;
  law.Compute(x, ref, 0.5, &out);
  EXPECT_NEAR(out.thrust, (1.008 + 0.5) * 9.81, 1e-12);
  EXPECT_LT((out.desired_attitude - Eigen::Matrix3d::Identity()).norm(), 1e-15);
  // A negative estimate is clamped to zero.
  law.Compute(x, ref, -0.3, &out);
  EXPECT_NEAR(out.thrust, 1.008 * 9.81, 1e-12);
  EXPECT_EQ(out.gains.kpl.norm(), 0.0);
}

TEST(ParameterAdaptiveControlLawTest, DesiredAttitudeIsARotationAlongTheForce) {
  std::mt19937 rng(9);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d f(n(rng), n(rng), n(rng));
    const Eigen::Vector3d heading(n(rng), n(rng), 0.0);
    const Eigen::Matrix3d rd =
        ParameterAdaptiveControlLaw::DesiredAttitude(f, heading.normalized());
    EXPECT_LT((rd.transpose() * rd - Eigen::Matrix3d::Identity()).norm(), 1e-14);
    EXPECT_NEAR(rd.determinant(), 1.0, 1e-14);
    EXPECT_LT((rd.col(2) - f.normalized()).norm(), 1e-14);
    // b1d' lies in the plane spanned by b1d and b3d (eq. 52), on b1d's side.
    EXPECT_NEAR(rd.col(0).dot(heading.normalized().cross(rd.col(2))), 0.0, 1e-14);
    EXPECT_GT(rd.col(0).dot(heading), 0.0);
  }
  // Degenerate inputs stay finite and valid.
  for (const Eigen::Vector3d& f :
       {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(3, 0, 0), Eigen::Vector3d(-1e-13, 0, 0)}) {
    const Eigen::Matrix3d rd =
        ParameterAdaptiveControlLaw::DesiredAttitude(f, Eigen::Vector3d::UnitX());
    EXPECT_TRUE(rd.allFinite());
    EXPECT_LT((rd.transpose() * rd - Eigen::Matrix3d::Identity()).norm(), 1e-14);
    if (f.norm() > 1e-12) {
      EXPECT_LT((rd.col(2) - f.normalized()).norm(), 1e-14);
    }
  }
}

TEST(ParameterAdaptiveControlLawTest, RejectsBadModel) {
  ControllerModel m;
  m.cable_length = 0.0;
  EXPECT_THROW(ParameterAdaptiveControlLaw(m, PaperGainSchedule()), std::invalid_argument);
  m = ControllerModel{};
  m.heading.setZero();
  EXPECT_THROW(ParameterAdaptiveControlLaw(m, PaperGainSchedule()), std::invalid_argument);
}

}  // namespace
}  // namespace slung
