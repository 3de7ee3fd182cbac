#include "systems/baseline/sliding_mode_control_law.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "systems/plant/slung_load_state.h"

namespace slung {
namespace {

bool PositiveFinite(double x) { return x > 0.0 && std::isfinite(x); }

double Saturate(double x) { return std::clamp(x, -1.0, 1.0); }

// Keeps a diagonal entry of M away from zero with its sign: M_yy = 1 − (c₁/L) cα/cβ can only
// vanish for swings far outside Assumption 2 (cβ ≤ c₁/L), where the law is not meant to work;
// the clamp keeps the command finite there.
double GuardPivot(double m) {
  constexpr double kMin = 0.05;
  if (std::abs(m) >= kMin) return m;
  return m >= 0.0 ? kMin : -kMin;
}

}  // namespace

SlidingModeControlLaw::SlidingModeControlLaw(const ControllerModel& model,
                                             const SlidingModeGains& gains)
    : PositionControlLaw(model, "SlidingModeControlLaw"), gains_(gains) {
  for (int i = 0; i < 3; ++i) {
    if (!PositiveFinite(gains_.switching_gain[i]) || !PositiveFinite(gains_.boundary_layer[i])) {
      throw std::invalid_argument(
          "SlidingModeControlLaw: switching gains and boundary layers must be positive");
    }
  }
  if (!std::isfinite(gains_.lambda_horizontal) || !std::isfinite(gains_.lambda_vertical) ||
      !std::isfinite(gains_.swing_angle) || !(gains_.swing_rate < model_.cable_length) ||
      !std::isfinite(gains_.swing_rate)) {
    throw std::invalid_argument(
        "SlidingModeControlLaw: surface coefficients must be finite with c1 < L");
  }
}

std::unique_ptr<PositionControlLaw> SlidingModeControlLaw::Clone() const {
  return std::make_unique<SlidingModeControlLaw>(*this);
}

void SlidingModeControlLaw::Compute(const StateVector& x, const ReferenceSample& ref,
                                    double mass_estimate, PositionControlOutput* out) const {
  const double mq = model_.quadrotor_mass;
  const double length = model_.cable_length;
  const double g = model_.gravity;
  const double m_hat = std::max(mass_estimate, 0.0);
  const SlidingModeGains& k = gains_;

  const auto [p, v, n, n_dot] = Kinematics(x);

  const Eigen::Vector4d swing = SwingFromCable(n, n_dot);
  const double alpha = swing(0), beta = swing(1), alpha_dot = swing(2), beta_dot = swing(3);
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  const double cb = std::max(std::cos(beta), 1e-9), sb = std::sin(beta);
  const Eigen::Vector3d p2(0.0, ca, -sa);
  const Eigen::Vector3d p3(-cb, -sb * sa, -sb * ca);

  // Lag angles: θ̈ = −(g/L)θ − (ẍ_q)/L to first order on both axes.
  const Eigen::Vector2d theta(beta, -alpha);
  const Eigen::Vector2d theta_dot(beta_dot, -alpha_dot);

  const Eigen::Vector3d e = p - ref.position;
  const Eigen::Vector3d e_dot = v - ref.velocity;
  const Eigen::Vector3d lambda(k.lambda_horizontal, k.lambda_horizontal, k.lambda_vertical);
  Eigen::Vector3d s = e_dot + lambda.cwiseProduct(e);
  s.head<2>() += k.swing_rate * theta_dot + k.swing_angle * theta;

  // Swing acceleration for v = 0 (eq. 15 with F_d; ω_L of eq. 42 with the corrected second
  // entry), then ṡ = M v + f.
  const Eigen::Vector3d w = Eigen::Vector3d(0.0, 0.0, g) + ref.acceleration;
  const double alpha_dd0 = 2.0 * alpha_dot * beta_dot * sb / cb + p2.dot(w) / (length * cb);
  const double beta_dd0 = -sb * cb * alpha_dot * alpha_dot + p3.dot(w) / length;
  const Eigen::Vector2d theta_dd0(beta_dd0, -alpha_dd0);
  Eigen::Vector3d f = lambda.cwiseProduct(e_dot);
  f.head<2>() += k.swing_rate * theta_dd0 + k.swing_angle * theta_dot;

  Eigen::Vector3d r;
  for (int i = 0; i < 3; ++i) {
    r[i] = -f[i] - k.switching_gain[i] * Saturate(s[i] / k.boundary_layer[i]);
  }
  // M = I + (c₁/L)[p3ᵀ; −p2ᵀ/cβ; 0]: back substitution.
  const double c = k.swing_rate / length;
  const double m_xx = GuardPivot(1.0 + c * p3.x());
  const double m_xy = c * p3.y();
  const double m_xz = c * p3.z();
  const double m_yy = GuardPivot(1.0 - c * p2.y() / cb);
  const double m_yz = -c * p2.z() / cb;
  Eigen::Vector3d u;
  u.z() = r.z();
  u.y() = (r.y() - m_yz * u.z()) / m_yy;
  u.x() = (r.x() - m_xy * u.y() - m_xz * u.z()) / m_xx;

  // The var-param model (eqs. 39–40 with the corrected centripetal term, 50–51) with m̂.
  const Eigen::Vector3d gravity(0.0, 0.0, g);
  const Eigen::Vector3d omega_q =
      (m_hat * length * n_dot.squaredNorm() / (mq + m_hat)) * n - gravity - ref.acceleration;
  const Eigen::Vector3d a = -omega_q + u;
  const Eigen::Vector3d force = mq * a + m_hat * n.dot(a) * n;

  out->force = force;
  out->thrust = force.norm();
  out->desired_attitude = DesiredAttitude(force, model_.heading);
  out->u_q = u;
  out->swing = swing;
  out->surface = s;
}

}  // namespace slung
