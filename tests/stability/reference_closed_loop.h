#pragma once

// Test-only reference: the nonlinear closed loop of the paper's position controller, written
// from first principles and independently of design/, so that finite differences of it check
// the hand-derived linearisations (A2, the estimator loop, the mass-error loop).
//
// Plant: Newton's laws for a quadrotor (point mass m_q, force F, gravity) and a point payload
// m_p on a taut massless cable of length L along the unit vector n = p1(α, β) of eq. (2):
//   m_q p̈_q = F − m_q g e_z + T n,   m_p (p̈_q + L n̈) = −m_p g e_z − T n,   n·n̈ = −|ṅ|²,
// solved as one 7×7 linear system for (p̈_q, n̈, T); γ̈ follows from n̈ = J γ̈ + J̇ γ̇.
// Controller (perfect attitude, F = F_d, hover p_d = 0): eqs. (50), (67), (68) with
//   g_q⁻¹ = m_q I + m̂ n nᵀ (the exact inverse of (39) with the estimate) and
//   ω_q = m̂ L |ṅ|²/(m_q + m̂) n − G, and the estimator ṁ̂ = sign · k_m u_q(3).
// State: [p_q (3), v_q (3), α, β, α̇, β̇, m̂] (11); with m̂ frozen its derivative is zero.

#include <Eigen/Dense>
#include <cmath>
#include <functional>

#include "systems/controllers/gain_schedule.h"

namespace slung::testing {

using Vector11d = Eigen::Matrix<double, 11, 1>;
using Matrix11d = Eigen::Matrix<double, 11, 11>;

struct ReferenceClosedLoop {
  double quadrotor_mass = 1.008;
  double payload_mass = 0.5;
  double cable_length = 1.0;
  double gravity = 9.81;
  std::function<PositionGains(double)> gains;
  double estimator_sign = 1.0;
  // The controller's model when it differs from the plant (0: the true value).
  double assumed_cable_length = 0.0;
  double assumed_quadrotor_mass = 0.0;
  bool estimate_is_state = true;  // false: m̂ is frozen (ṁ̂ = 0)

  Vector11d Derivative(const Vector11d& x) const {
    const Eigen::Vector3d p = x.segment<3>(0);
    const Eigen::Vector3d v = x.segment<3>(3);
    const double al = x(6), be = x(7), ald = x(8), bed = x(9), m_hat = x(10);
    const double sa = std::sin(al), ca = std::cos(al), sb = std::sin(be), cb = std::cos(be);
    const Eigen::Vector3d p1(sb, -cb * sa, -cb * ca);
    const Eigen::Vector3d p2(0.0, ca, -sa);
    const Eigen::Vector3d p3(-cb, -sb * sa, -sb * ca);
    const Eigen::Vector3d d_alpha(0.0, -cb * ca, cb * sa);  // ∂p1/∂α
    const Eigen::Vector3d d_beta(cb, sb * sa, sb * ca);     // ∂p1/∂β
    const Eigen::Vector3d n_dot = d_alpha * ald + d_beta * bed;

    const PositionGains k = gains(m_hat);
    const Eigen::Vector2d gamma(al, be), gamma_dot(ald, bed);
    const Eigen::Vector3d uq = -k.kpq.cwiseProduct(p) - k.kdq.cwiseProduct(v);
    const Eigen::Vector2d ul = -k.kpl.cwiseProduct(gamma) - k.kdl.cwiseProduct(gamma_dot);
    const Eigen::Vector3d G(0.0, 0.0, gravity);
    const double l = cable_length, mq = quadrotor_mass, mp = payload_mass;
    const double lc = assumed_cable_length > 0.0 ? assumed_cable_length : l;
    const double mqc = assumed_quadrotor_mass > 0.0 ? assumed_quadrotor_mass : mq;
    const Eigen::Vector3d omega_q = m_hat * lc * n_dot.squaredNorm() / (mqc + m_hat) * p1 - G;
    Eigen::Matrix<double, 3, 2> b;
    b.col(0) = cb * p2;
    b.col(1) = p3;
    const Eigen::Matrix3d g_q_inverse =
        mqc * Eigen::Matrix3d::Identity() + m_hat * p1 * p1.transpose();
    const Eigen::Vector3d force = g_q_inverse * (-omega_q + uq + lc * b * ul);

    // Unknowns (p̈_q, n̈, T).
    Eigen::Matrix<double, 7, 7> m = Eigen::Matrix<double, 7, 7>::Zero();
    Eigen::Matrix<double, 7, 1> rhs;
    m.block<3, 3>(0, 0) = mq * Eigen::Matrix3d::Identity();
    m.block<3, 1>(0, 6) = -p1;
    rhs.segment<3>(0) = force - mq * G;
    m.block<3, 3>(3, 0) = mp * Eigen::Matrix3d::Identity();
    m.block<3, 3>(3, 3) = mp * l * Eigen::Matrix3d::Identity();
    m.block<3, 1>(3, 6) = p1;
    rhs.segment<3>(3) = -mp * G;
    m.block<1, 3>(6, 3) = p1.transpose();
    rhs(6) = -n_dot.squaredNorm();
    const Eigen::Matrix<double, 7, 1> sol = m.fullPivLu().solve(rhs);

    const Eigen::Vector3d d_aa(0.0, cb * sa, cb * ca);
    const Eigen::Vector3d d_ab(0.0, sb * ca, -sb * sa);
    const Eigen::Vector3d d_bb(-sb, cb * sa, cb * ca);
    const Eigen::Vector3d j_dot_gamma_dot =
        d_aa * ald * ald + 2.0 * d_ab * ald * bed + d_bb * bed * bed;
    Eigen::Matrix<double, 3, 2> j;
    j.col(0) = d_alpha;
    j.col(1) = d_beta;
    const Eigen::Vector2d gamma_ddot =
        (j.transpose() * j).ldlt().solve(j.transpose() * (sol.segment<3>(3) - j_dot_gamma_dot));

    Vector11d dx;
    dx.segment<3>(0) = v;
    dx.segment<3>(3) = sol.segment<3>(0);
    dx.segment<2>(6) = gamma_dot;
    dx.segment<2>(8) = gamma_ddot;
    dx(10) = estimate_is_state ? estimator_sign * k.km * uq(2) : 0.0;
    return dx;
  }

  /// Central-difference Jacobian of Derivative at x.
  Matrix11d Jacobian(const Vector11d& x, double h = 1e-6) const {
    Matrix11d jac;
    for (int i = 0; i < 11; ++i) {
      Vector11d plus = x, minus = x;
      plus(i) += h;
      minus(i) -= h;
      jac.col(i) = (Derivative(plus) - Derivative(minus)) / (2.0 * h);
    }
    return jac;
  }
};

/// The affine gains of Table 2, typed in here from the paper rather than taken from
/// PaperGainSchedule, so that tests of design/ do not inherit a mistake in it.
inline PositionGains Table2Gains(double m) {
  PositionGains k;
  k.kpq = Eigen::Vector3d(1.0, 1.0, 6.0);
  k.kdq = Eigen::Vector3d(0.6 * (5.0 - m), 0.6 * (5.0 - m), 7.0);
  k.kpl = Eigen::Vector2d(16.0 * m / 5.0, 16.0 * m / 5.0);
  k.kdl = Eigen::Vector2d(2.0 * m, 2.0 * m);
  k.km = 1.0 / 3.0;
  return k;
}

}  // namespace slung::testing
