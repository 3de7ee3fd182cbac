#include "systems/baseline/sliding_mode_design.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace slung {
namespace {

bool PositiveFinite(double x) { return x > 0.0 && std::isfinite(x); }

// Roots of the monic polynomial with coefficients c (highest first, c[0] = 1).
Eigen::VectorXcd Roots(const Eigen::VectorXd& c) {
  const int n = static_cast<int>(c.size()) - 1;
  Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(n, n);
  for (int j = 0; j < n; ++j) companion(0, j) = -c[j + 1] / c[0];
  for (int i = 1; i < n; ++i) companion(i, i - 1) = 1.0;
  return Eigen::EigenSolver<Eigen::MatrixXd>(companion, false).eigenvalues();
}

}  // namespace

SlidingModeGains DesignSlidingModeGains(const SlidingModeDesign& d, double cable_length,
                                        double gravity) {
  if (!PositiveFinite(d.position_bandwidth) || !PositiveFinite(d.swing_frequency) ||
      !PositiveFinite(d.horizontal_reaching_rate) || !PositiveFinite(d.vertical_bandwidth) ||
      !PositiveFinite(d.vertical_reaching_rate)) {
    throw std::invalid_argument(
        "DesignSlidingModeGains: bandwidths, swing frequency and reaching rates must be "
        "positive");
  }
  if (!(d.swing_damping >= 0.0 && d.swing_damping < 1.0)) {
    throw std::invalid_argument("DesignSlidingModeGains: swing damping must be in [0, 1)");
  }
  if (!PositiveFinite(cable_length) || !PositiveFinite(gravity)) {
    throw std::invalid_argument("DesignSlidingModeGains: L and g must be positive");
  }
  for (int i = 0; i < 3; ++i) {
    if (!PositiveFinite(d.switching_gain[i])) {
      throw std::invalid_argument("DesignSlidingModeGains: switching gains must be positive");
    }
  }
  const double wp = d.position_bandwidth;
  const double ws = d.swing_frequency;
  const double zeta = d.swing_damping;
  const double a2 = wp + 2.0 * zeta * ws;
  const double a1 = ws * ws + 2.0 * zeta * ws * wp;
  const double a0 = wp * ws * ws;
  SlidingModeGains g;
  g.swing_rate = cable_length - gravity / a1;
  g.lambda_horizontal = a0 / a1;
  g.swing_angle = cable_length * g.lambda_horizontal - a2 * gravity / a1;
  g.lambda_vertical = d.vertical_bandwidth;
  g.switching_gain = d.switching_gain;
  g.boundary_layer.x() = d.switching_gain.x() / d.horizontal_reaching_rate;
  g.boundary_layer.y() = d.switching_gain.y() / d.horizontal_reaching_rate;
  g.boundary_layer.z() = d.switching_gain.z() / d.vertical_reaching_rate;
  return g;
}

Eigen::Matrix<double, 5, 1> VarParamHorizontalPolynomial(const PositionGains& k,
                                                         double cable_length, double gravity) {
  const double w2 = gravity / cable_length;
  const double kpq = k.kpq.x(), kdq = k.kdq.x(), kpl = k.kpl.y(), kdl = k.kdl.y();
  Eigen::Matrix<double, 5, 1> c;
  c << 1.0, kdq + kdl, kpq + kpl + w2, kdq * w2, kpq * w2;
  return c;
}

Eigen::Matrix<double, 5, 1> SmcHorizontalPolynomial(const SlidingModeDesign& d) {
  // Multiply (p + κ)(p + ω_p) by p² + 2ζω_s p + ω_s².
  const double k = d.horizontal_reaching_rate, wp = d.position_bandwidth;
  const double b1 = k + wp, b0 = k * wp;
  const double q1 = 2.0 * d.swing_damping * d.swing_frequency;
  const double q0 = d.swing_frequency * d.swing_frequency;
  Eigen::Matrix<double, 5, 1> c;
  c << 1.0, b1 + q1, b0 + b1 * q1 + q0, b0 * q1 + b1 * q0, b0 * q0;
  return c;
}

SlidingModeDesign MatchVarParamAtHover(const PositionGains& gains, double cable_length,
                                       double gravity, const Eigen::Vector3d& switching_gain) {
  const Eigen::VectorXcd roots = Roots(VarParamHorizontalPolynomial(gains, cable_length, gravity));
  std::vector<double> real;
  std::complex<double> pair(0.0, 0.0);
  int complex_count = 0;
  for (int i = 0; i < roots.size(); ++i) {
    if (!(roots[i].real() < 0.0)) {
      throw std::invalid_argument(
          "MatchVarParamAtHover: the var-param closed loop is not stable at hover");
    }
    if (std::abs(roots[i].imag()) > 1e-9 * std::abs(roots[i])) {
      ++complex_count;
      if (roots[i].imag() > 0.0) pair = roots[i];
    } else {
      real.push_back(roots[i].real());
    }
  }
  if (complex_count != 2 || real.size() != 2) {
    throw std::invalid_argument(
        "MatchVarParamAtHover: expected one oscillatory swing mode and two real poles in the "
        "var-param closed loop; give the SMC design explicitly");
  }
  std::sort(real.begin(), real.end());  // most negative first
  SlidingModeDesign d;
  d.position_bandwidth = -real[1];
  d.horizontal_reaching_rate = -real[0];
  d.swing_frequency = std::abs(pair);
  d.swing_damping = -pair.real() / std::abs(pair);
  // Vertical: p² + k_dq p + k_pq.
  const double kd = gains.kdq.z(), kp = gains.kpq.z();
  if (!PositiveFinite(kd) || !PositiveFinite(kp)) {
    throw std::invalid_argument("MatchVarParamAtHover: vertical gains must be positive");
  }
  const double disc = kd * kd - 4.0 * kp;
  if (disc >= 0.0) {
    const double r = std::sqrt(disc);
    d.vertical_bandwidth = 0.5 * (kd - r);
    d.vertical_reaching_rate = 0.5 * (kd + r);
  } else {
    d.vertical_bandwidth = d.vertical_reaching_rate = std::sqrt(kp);
  }
  d.switching_gain = switching_gain;
  return d;
}

}  // namespace slung
