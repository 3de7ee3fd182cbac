#include "systems/plant/slung_load_dynamics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "systems/plant/slung_load_parameters.h"
#include "systems/plant/slung_load_state.h"

namespace slung {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Eigen::Vector4d;
using State = SlungLoadDynamics::StateVector;
using Swing = SlungLoadDynamics::SwingVector;

constexpr double kPi = 3.14159265358979323846;

// A random state with the swing angles away from the β = ±90° chart singularity.
struct RandomCase {
  Swing swing;
  State x;
  SlungLoadInput u;
};

class RandomCases {
 public:
  explicit RandomCases(unsigned seed) : rng_(seed) {}
  double Uniform(double lo, double hi) { return std::uniform_real_distribution<>(lo, hi)(rng_); }
  Vector3d UniformVector(double lo, double hi) {
    return Vector3d(Uniform(lo, hi), Uniform(lo, hi), Uniform(lo, hi));
  }
  RandomCase Next(bool with_payload_force) {
    RandomCase c;
    c.swing = Swing(Uniform(-kPi, kPi), Uniform(-1.2, 1.2), Uniform(-2, 2), Uniform(-2, 2));
    Vector4d q(Uniform(-1, 1), Uniform(-1, 1), Uniform(-1, 1), Uniform(-1, 1));
    c.x = SlungLoadDynamics::MakeState(UniformVector(-5, 5), UniformVector(-3, 3), c.swing,
                                       q.normalized(), UniformVector(-2, 2));
    c.u.thrust = Uniform(2, 30);
    c.u.torque = UniformVector(-0.1, 0.1);
    c.u.force_quadrotor = UniformVector(-3, 3);
    if (with_payload_force) c.u.force_payload = UniformVector(-3, 3);
    return c;
  }

 private:
  std::mt19937 rng_;
};

// The paper's orthonormal frame attached to the cable (eq. 2 and the text after eq. 3), with
// p3 = −∂p1/∂β (the printed third entry −sα cα is a misprint for −sβ cα).
struct CableFrame {
  Vector3d p1, p2, p3;
};
CableFrame Frame(double alpha, double beta) {
  const double sa = std::sin(alpha), ca = std::cos(alpha);
  const double sb = std::sin(beta), cb = std::cos(beta);
  return {Vector3d(sb, -cb * sa, -cb * ca), Vector3d(0, ca, -sa),
          Vector3d(-cb, -sb * sa, -sb * ca)};
}

// (α̈, β̈) by differentiating β = asin n_x and α = atan2(−n_y, −n_z) twice in time.
Eigen::Vector2d SwingAccelerationFromCable(const Vector3d& n, const Vector3d& nd,
                                           const Vector3d& ndd) {
  const double c2 = 1.0 - n.x() * n.x();
  const double beta_ddot = ndd.x() / std::sqrt(c2) + n.x() * nd.x() * nd.x() / std::pow(c2, 1.5);
  const double d = n.y() * n.y() + n.z() * n.z();
  const double num = n.z() * nd.y() - n.y() * nd.z();
  const double num_dot = n.z() * ndd.y() - n.y() * ndd.z();
  const double d_dot = 2.0 * (n.y() * nd.y() + n.z() * nd.z());
  return Eigen::Vector2d(num_dot / d - num * d_dot / (d * d), beta_ddot);
}

TEST(SlungLoadParametersTest, DefaultsAreValid) {
  EXPECT_NO_THROW(SlungLoadParameters{}.Validate());
}

TEST(SlungLoadParametersTest, ValidateNamesTheOffendingField) {
  const auto expect_rejected = [](SlungLoadParameters p, const std::string& field) {
    try {
      p.Validate();
      ADD_FAILURE() << field << " was accepted";
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(field), std::string::npos) << what;
      EXPECT_NE(what.find("positive"), std::string::npos) << what;
    }
  };
  for (double bad : {0.0, -1.0, std::nan(""), HUGE_VAL}) {
    SlungLoadParameters p;
    p.quadrotor_mass = bad;
    expect_rejected(p, "quadrotor_mass");
    p = {};
    p.payload_mass = bad;
    expect_rejected(p, "payload_mass");
    p = {};
    p.cable_length = bad;
    expect_rejected(p, "cable_length");
    p = {};
    p.gravity = bad;
    expect_rejected(p, "gravity");
    p = {};
    p.inertia_diagonal[2] = bad;
    expect_rejected(p, "inertia_diagonal[2]");
  }
  SlungLoadParameters p;
  p.payload_mass = -1;
  EXPECT_THROW(SlungLoadDynamics{p}, std::invalid_argument);
}

TEST(SlungLoadDynamicsTest, HoverIsAnEquilibriumWithTensionEqualToPayloadWeight) {
  const SlungLoadParameters p;
  const SlungLoadDynamics dynamics(p);
  const State x = SlungLoadDynamics::MakeState(Vector3d(1, -2, 3), Vector3d::Zero(), Swing::Zero());
  SlungLoadInput u;
  u.thrust = (p.quadrotor_mass + p.payload_mass) * p.gravity;
  SlungLoadEvaluation e;
  dynamics.Evaluate(x, u, &e);
  EXPECT_LT(e.derivative.cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_NEAR(e.tension, p.payload_mass * p.gravity, 1e-14);
  EXPECT_LT(e.payload_acceleration.norm(), 1e-14);
}

// Test (2): the Cartesian plant against the paper's α–β model (14)–(15), written out here from
// the paper's symbols with the corrected terms: the centripetal factor |ṗ1|² = cβ² α̇² + β̇²
// in (12), p3 = [−cβ, −sβ sα, −sβ cα], g_L = [p2ᵀ/cβ; p3ᵀ]/(m_q L) from (41), and
// C2 = [2 α̇ β̇ sβ/cβ, −sβ cβ α̇²] in (13). F is the total force on the quadrotor except gravity.
// The paper has no force on the payload; with one (F_l), projecting m_p p̈_l = −T p1 − m_p G + F_l
// onto p1, p2, p3 adds (p1·F_l) p1/(m_q + m_p) to (14) and −[p2ᵀ/cβ; p3ᵀ] F_l/(m_p L) to (15).
void ExpectPaperModel(bool with_payload_force, unsigned seed) {
  SlungLoadParameters p;
  p.payload_mass = 0.8;
  p.cable_length = 0.7;
  const SlungLoadDynamics dynamics(p);
  const double mq = p.quadrotor_mass, mp = p.payload_mass, length = p.cable_length;
  const Vector3d G(0, 0, p.gravity);
  RandomCases cases(seed);
  for (int i = 0; i < 500; ++i) {
    const RandomCase c = cases.Next(with_payload_force);
    const double alpha = c.swing[0], beta = c.swing[1];
    const double alpha_dot = c.swing[2], beta_dot = c.swing[3];
    const double sb = std::sin(beta), cb = std::cos(beta);
    const CableFrame f = Frame(alpha, beta);
    const Matrix3d R =
        Eigen::Quaterniond(c.x[12], c.x[13], c.x[14], c.x[15]).normalized().toRotationMatrix();
    const Vector3d F = R * Vector3d(0, 0, c.u.thrust) + c.u.force_quadrotor;
    const Vector3d& Fl = c.u.force_payload;

    const Matrix3d M11 = (Matrix3d::Identity() - mp / (mq + mp) * f.p1 * f.p1.transpose()) / mq;
    const Vector3d C1 =
        mp * length * (cb * cb * alpha_dot * alpha_dot + beta_dot * beta_dot) / (mq + mp) * f.p1 -
        G;
    const Vector3d accel_paper = M11 * F + C1 + f.p1.dot(Fl) / (mq + mp) * f.p1;
    const double alpha_ddot_paper =
        (f.p2.dot(F) / mq - f.p2.dot(Fl) / mp) / (cb * length) + 2 * alpha_dot * beta_dot * sb / cb;
    const double beta_ddot_paper =
        (f.p3.dot(F) / mq - f.p3.dot(Fl) / mp) / length - sb * cb * alpha_dot * alpha_dot;

    SlungLoadEvaluation e;
    dynamics.Evaluate(c.x, c.u, &e);
    const Vector3d n = c.x.segment<3>(6);
    const Vector3d nd = e.derivative.segment<3>(6);
    const Vector3d ndd = e.derivative.segment<3>(9);
    const Eigen::Vector2d swing_ddot = SwingAccelerationFromCable(n, nd, ndd);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(e.quadrotor_acceleration[k], accel_paper[k], 1e-10 * (1 + accel_paper.norm()))
          << "case " << i;
    }
    EXPECT_NEAR(swing_ddot[0], alpha_ddot_paper, 1e-10 * (1 + std::abs(alpha_ddot_paper)))
        << "case " << i;
    EXPECT_NEAR(swing_ddot[1], beta_ddot_paper, 1e-10 * (1 + std::abs(beta_ddot_paper)))
        << "case " << i;
    // The rates the state carries are those of the chart.
    EXPECT_NEAR(nd.x() / cb, beta_dot, 1e-12);
  }
}

TEST(SlungLoadDynamicsTest, MatchesThePaperSwingAngleModel) {
  ExpectPaperModel(/*with_payload_force=*/false, 7);
}

TEST(SlungLoadDynamicsTest, MatchesThePaperSwingAngleModelExtendedWithAPayloadForce) {
  ExpectPaperModel(/*with_payload_force=*/true, 8);
}

// The printed forms differ from the derived model; these show that each erratum matters.
TEST(SlungLoadDynamicsTest, PrintedFormsOfTheModelAreWrong) {
  const double alpha = 0.4, beta = -0.3, alpha_dot = 0.9, beta_dot = 1.3;
  const CableFrame f = Frame(alpha, beta);
  const double sa = std::sin(alpha), ca = std::cos(alpha);
  const double sb = std::sin(beta), cb = std::cos(beta);
  // Printed p3 = [−cβ, −sα sβ, −sα cα] is not orthogonal to p1; the corrected one is, and it
  // equals −∂p1/∂β (central difference).
  const Vector3d p3_printed(-cb, -sa * sb, -sa * ca);
  EXPECT_GT(std::abs(p3_printed.dot(f.p1)), 1e-2);
  EXPECT_NEAR(f.p3.dot(f.p1), 0.0, 1e-15);
  EXPECT_NEAR(f.p3.dot(f.p2), 0.0, 1e-15);
  EXPECT_NEAR(f.p2.dot(f.p1), 0.0, 1e-15);
  const double h = 1e-6;
  const Vector3d dp1_dbeta = (Frame(alpha, beta + h).p1 - Frame(alpha, beta - h).p1) / (2 * h);
  EXPECT_LT((dp1_dbeta + f.p3).norm(), 1e-9);

  // |ṅ|² includes β̇²: the printed centripetal factor cβ² α̇² alone is too small.
  Vector3d n, nd;
  SlungLoadDynamics::CableFromSwing(Swing(alpha, beta, alpha_dot, beta_dot), &n, &nd);
  EXPECT_NEAR(nd.squaredNorm(), cb * cb * alpha_dot * alpha_dot + beta_dot * beta_dot, 1e-14);
  EXPECT_GT(nd.squaredNorm() - cb * cb * alpha_dot * alpha_dot, 1.0);

  // With F = 0 the swing accelerations are the velocity terms C2; the plant (free fall, F = 0)
  // gives −sβ cβ α̇², not the printed −cβ sα α̇².
  SlungLoadParameters p;
  const SlungLoadDynamics dynamics(p);
  const State x = SlungLoadDynamics::MakeState(Vector3d::Zero(), Vector3d::Zero(),
                                               Swing(alpha, beta, alpha_dot, beta_dot));
  SlungLoadEvaluation e;
  dynamics.Evaluate(x, SlungLoadInput{}, &e);
  const Eigen::Vector2d swing_ddot =
      SwingAccelerationFromCable(n, e.derivative.segment<3>(6), e.derivative.segment<3>(9));
  EXPECT_NEAR(swing_ddot[0], 2 * alpha_dot * beta_dot * sb / cb, 1e-12);
  EXPECT_NEAR(swing_ddot[1], -sb * cb * alpha_dot * alpha_dot, 1e-12);
  EXPECT_GT(std::abs(swing_ddot[1] - (-cb * sa * alpha_dot * alpha_dot)), 0.1);
}

// The reduced equations satisfy the unreduced Newton equations of the two bodies and the
// kinematics of the rigid cable, with the returned tension, for arbitrary external forces.
TEST(SlungLoadDynamicsTest, SatisfiesNewtonEquationsOfBothBodiesAndTheCableConstraint) {
  SlungLoadParameters p;
  p.quadrotor_mass = 1.3;
  p.payload_mass = 0.35;
  p.cable_length = 1.7;
  p.gravity = 9.7;
  const SlungLoadDynamics dynamics(p);
  const Vector3d e3 = Vector3d::UnitZ();
  RandomCases cases(11);
  for (int i = 0; i < 300; ++i) {
    const RandomCase c = cases.Next(/*with_payload_force=*/true);
    SlungLoadEvaluation e;
    dynamics.Evaluate(c.x, c.u, &e);
    const Vector3d n = c.x.segment<3>(6);
    const Vector3d nd = c.x.segment<3>(9);
    const Matrix3d R =
        Eigen::Quaterniond(c.x[12], c.x[13], c.x[14], c.x[15]).normalized().toRotationMatrix();
    const Vector3d quad_residual = p.quadrotor_mass * e.quadrotor_acceleration -
                                   (c.u.thrust * R.col(2) - p.quadrotor_mass * p.gravity * e3 +
                                    c.u.force_quadrotor + e.tension * n);
    const Vector3d payload_residual =
        p.payload_mass * e.payload_acceleration -
        (-e.tension * n - p.payload_mass * p.gravity * e3 + c.u.force_payload);
    const Vector3d kinematic_residual =
        e.payload_acceleration -
        (e.quadrotor_acceleration + p.cable_length * e.derivative.segment<3>(9));
    EXPECT_LT(quad_residual.norm(), 1e-11) << "case " << i;
    EXPECT_LT(payload_residual.norm(), 1e-11) << "case " << i;
    EXPECT_LT(kinematic_residual.norm(), 1e-11) << "case " << i;
    // Second derivative of n·n = 1.
    EXPECT_NEAR(n.dot(e.derivative.segment<3>(9)), -nd.squaredNorm(), 1e-12) << "case " << i;
    EXPECT_NEAR(n.dot(e.derivative.segment<3>(6)), 0.0, 1e-14) << "case " << i;
  }
}

// dE/dt along the vector field equals the power of the applied forces and torque:
// f (R e3)·v_q + F_q·v_q + F_l·v_l + τ·Ω. Energy is written out here, not taken from the class.
TEST(SlungLoadDynamicsTest, EnergyRateEqualsInputPower) {
  const SlungLoadParameters p;
  const SlungLoadDynamics dynamics(p);
  const auto energy = [&p](const State& x) {
    const Vector3d v = x.segment<3>(3);
    const Vector3d n = x.segment<3>(6).normalized();
    const Vector3d nd = x.segment<3>(9) - n.dot(x.segment<3>(9)) * n;
    const Vector3d vl = v + p.cable_length * nd;
    const Vector3d w = x.segment<3>(16);
    const double zl = x[2] + p.cable_length * n.z();
    return 0.5 * p.quadrotor_mass * v.squaredNorm() + 0.5 * p.payload_mass * vl.squaredNorm() +
           0.5 * (w.array().square() * p.inertia_diagonal.array()).sum() +
           p.gravity * (p.quadrotor_mass * x[2] + p.payload_mass * zl);
  };
  RandomCases cases(3);
  for (int i = 0; i < 100; ++i) {
    const RandomCase c = cases.Next(/*with_payload_force=*/true);
    EXPECT_NEAR(dynamics.TotalEnergy(c.x), energy(c.x), 1e-12 * (1 + std::abs(energy(c.x))));
    const State xdot = dynamics.Derivative(c.x, c.u);
    const double h = 1e-5;
    const double rate = (energy(c.x + h * xdot) - energy(c.x - h * xdot)) / (2 * h);
    const Matrix3d R =
        Eigen::Quaterniond(c.x[12], c.x[13], c.x[14], c.x[15]).normalized().toRotationMatrix();
    const Vector3d v = c.x.segment<3>(3);
    const Vector3d vl = v + p.cable_length * c.x.segment<3>(9);
    const double power = c.u.thrust * R.col(2).dot(v) + c.u.force_quadrotor.dot(v) +
                         c.u.force_payload.dot(vl) + c.u.torque.dot(c.x.segment<3>(16));
    EXPECT_NEAR(rate, power, 1e-6 * (1 + std::abs(power))) << "case " << i;
  }
}

TEST(SlungLoadDynamicsTest, HorizontalCableGivesFiniteDerivatives) {
  const SlungLoadParameters p;
  const SlungLoadDynamics dynamics(p);
  for (double beta : {kPi / 2, -kPi / 2}) {
    const State x = SlungLoadDynamics::MakeState(Vector3d::Zero(), Vector3d(0.3, 0, 0),
                                                 Swing(0.2, beta, 1.1, 0.7));
    SlungLoadInput u;
    u.thrust = 15;
    u.force_payload = Vector3d(0.1, 0.2, 0.3);
    SlungLoadEvaluation e;
    dynamics.Evaluate(x, u, &e);
    EXPECT_TRUE(e.derivative.allFinite());
    EXPECT_TRUE(std::isfinite(e.tension));
    EXPECT_TRUE(SlungLoadDynamics::SwingFromCable(x.segment<3>(6), x.segment<3>(9)).allFinite());
    EXPECT_NEAR(std::abs(x[6]), 1.0, 1e-15);
  }
}

// Drift of n off S², of ṅ off the tangent plane and of |q| off 1 does not change the physics.
TEST(SlungLoadDynamicsTest, ConstraintDriftDoesNotChangeThePhysics) {
  const SlungLoadParameters p;
  const SlungLoadDynamics dynamics(p);
  RandomCases cases(5);
  for (int i = 0; i < 50; ++i) {
    const RandomCase c = cases.Next(/*with_payload_force=*/true);
    State drifted = c.x;
    drifted.segment<3>(6) *= 1.05;
    drifted.segment<3>(9) += 0.2 * c.x.segment<3>(6);
    drifted.segment<4>(12) *= 0.97;
    SlungLoadEvaluation clean, dirty;
    dynamics.Evaluate(c.x, c.u, &clean);
    dynamics.Evaluate(drifted, c.u, &dirty);
    EXPECT_LT((clean.derivative.head<12>() - dirty.derivative.head<12>()).norm(), 1e-12);
    EXPECT_LT((clean.derivative.tail<3>() - dirty.derivative.tail<3>()).norm(), 1e-12);
    EXPECT_NEAR(clean.tension, dirty.tension, 1e-12);
    EXPECT_LT((SlungLoadDynamics::Normalized(drifted) - c.x).norm(), 1e-14);
  }
}

TEST(SlungLoadDynamicsTest, SwingAnglesRoundTripAndRatesMatchFiniteDifferences) {
  RandomCases cases(9);
  for (int i = 0; i < 200; ++i) {
    const Swing s(cases.Uniform(-3.1, 3.1), cases.Uniform(-1.5, 1.5), cases.Uniform(-2, 2),
                  cases.Uniform(-2, 2));
    Vector3d n, nd;
    SlungLoadDynamics::CableFromSwing(s, &n, &nd);
    EXPECT_NEAR(n.norm(), 1.0, 1e-15);
    EXPECT_NEAR(n.dot(nd), 0.0, 1e-14);
    EXPECT_LT((SlungLoadDynamics::SwingFromCable(n, nd) - s).norm(), 1e-12) << "case " << i;
    // ṅ is the time derivative of n(α(t), β(t)).
    const double h = 1e-6;
    Vector3d n_plus, n_minus, unused;
    SlungLoadDynamics::CableFromSwing(Swing(s[0] + h * s[2], s[1] + h * s[3], 0, 0), &n_plus,
                                      &unused);
    SlungLoadDynamics::CableFromSwing(Swing(s[0] - h * s[2], s[1] - h * s[3], 0, 0), &n_minus,
                                      &unused);
    EXPECT_LT(((n_plus - n_minus) / (2 * h) - nd).norm(), 1e-8) << "case " << i;
  }
}

TEST(SlungLoadDynamicsTest, RotationMatrixAndQuaternionRateAgreeWithEigenAndEq7) {
  RandomCases cases(13);
  for (int i = 0; i < 100; ++i) {
    const Vector4d q = Vector4d(cases.Uniform(-1, 1), cases.Uniform(-1, 1), cases.Uniform(-1, 1),
                                cases.Uniform(-1, 1));
    const Matrix3d R = SlungLoadDynamics::RotationMatrix(2.5 * q);  // normalises first
    const Matrix3d expected =
        Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
    EXPECT_LT((R - expected).norm(), 1e-14);
    // Ṙ = R Ω̂ (eq. 7) from the quaternion rate, by a central difference.
    const Vector3d omega = cases.UniformVector(-3, 3);
    State x =
        SlungLoadDynamics::MakeState(Vector3d::Zero(), Vector3d::Zero(), Swing::Zero(), q, omega);
    const State xdot = SlungLoadDynamics(SlungLoadParameters{}).Derivative(x, SlungLoadInput{});
    const double h = 1e-6;
    const Vector4d qn = x.segment<4>(12);
    const Matrix3d R_dot = (SlungLoadDynamics::RotationMatrix(qn + h * xdot.segment<4>(12)) -
                            SlungLoadDynamics::RotationMatrix(qn - h * xdot.segment<4>(12))) /
                           (2 * h);
    Matrix3d omega_hat;
    omega_hat << 0, -omega.z(), omega.y(), omega.z(), 0, -omega.x(), -omega.y(), omega.x(), 0;
    EXPECT_LT((R_dot - expected * omega_hat).norm(), 1e-8) << "case " << i;
    // The quaternion rate keeps |q| constant.
    EXPECT_NEAR(qn.dot(xdot.segment<4>(12)), 0.0, 1e-14);
  }
}

// Euler's equations (eq. 5): with zero torque, rotational kinetic energy and the angular
// momentum's magnitude are conserved, so their rates vanish.
TEST(SlungLoadDynamicsTest, TorqueFreeRotationConservesEnergyAndAngularMomentum) {
  const SlungLoadParameters p;
  RandomCases cases(17);
  for (int i = 0; i < 50; ++i) {
    const Vector3d w = cases.UniformVector(-5, 5);
    const State x = SlungLoadDynamics::MakeState(Vector3d::Zero(), Vector3d::Zero(), Swing::Zero(),
                                                 Vector4d(1, 0, 0, 0), w);
    const State xdot = SlungLoadDynamics(p).Derivative(x, SlungLoadInput{});
    const Vector3d w_dot = xdot.segment<3>(16);
    const Vector3d Jw = p.inertia_diagonal.cwiseProduct(w);
    const Vector3d Jw_dot = p.inertia_diagonal.cwiseProduct(w_dot);
    EXPECT_NEAR(Jw.dot(w_dot), 0.0, 1e-12);
    EXPECT_NEAR(Jw.dot(Jw_dot), 0.0, 1e-14);
  }
}

}  // namespace
}  // namespace slung
