#include "stability/disturbance_closed_loop.h"

#include <cmath>
#include <string>

#include "common/string_format.h"

namespace slung {
namespace {

// Product of two polynomials, highest power first.
Eigen::VectorXd Multiply(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  Eigen::VectorXd c = Eigen::VectorXd::Zero(a.size() + b.size() - 1);
  for (int i = 0; i < a.size(); ++i) {
    for (int j = 0; j < b.size(); ++j) c(i + j) += a(i) * b(j);
  }
  return c;
}

// Sum of two polynomials, highest power first, aligned at the constant term.
Eigen::VectorXd Add(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const Eigen::Index n = std::max(a.size(), b.size());
  Eigen::VectorXd c = Eigen::VectorXd::Zero(n);
  c.tail(a.size()) += a;
  c.tail(b.size()) += b;
  return c;
}

Eigen::VectorXd Poly(std::initializer_list<double> c) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(c.size()));
  int i = 0;
  for (double x : c) v(i++) = x;
  return v;
}

}  // namespace

Matrix14d DisturbanceAdaptiveClosedLoopMatrix(const PositionGains& gains, double payload_mass,
                                              const LinearModelParameters& model,
                                              const DisturbanceEstimatorParameters& estimator) {
  Matrix14d a = Matrix14d::Zero();
  a.topLeftCorner<11, 11>() =
      AugmentedClosedLoopMatrix(gains, payload_mass, model, EstimatorSign::kCorrected);
  constexpr int kV = ClosedLoopState::kVelocityError;
  constexpr int kR = ClosedLoopState::kSwingRate;
  constexpr int kD = DisturbanceLoopState::kDisturbance;
  const double length = model.cable_length;
  // E = [e2 e3]: α̈ sees +u_y / L, β̈ sees −u_x / L (as in ClosedLoopMatrix).
  for (int i = 0; i < 3; ++i) a(kV + i, kD + i) = -1.0;
  a(kR + 0, kD + 1) = -1.0 / length;
  a(kR + 1, kD + 0) = +1.0 / length;
  for (int i = 0; i < 3; ++i) {
    const double c = estimator.rate(i);
    a(kD + i, ClosedLoopState::kPositionError + i) = c * gains.kpq(i);
    a(kD + i, kV + i) = c * gains.kdq(i);
    a(kD + i, kD + i) = -estimator.leakage(i);
  }
  return a;
}

Eigen::VectorXd HorizontalDisturbanceCharacteristicPolynomial(const SwingBlockGains& g,
                                                              double cable_length, double gravity,
                                                              double rate, double leakage) {
  const double w = gravity / cable_length;
  const Eigen::VectorXd swing = Poly({1.0, g.kd_swing, g.kp_swing + w});
  const Eigen::VectorXd first = Multiply(Poly({1.0, leakage, 0.0, 0.0}), swing);
  const Eigen::VectorXd second =
      Multiply(Multiply(Poly({g.kd_position, g.kp_position}), Poly({1.0, leakage + rate})),
               Poly({1.0, 0.0, w}));
  return Add(first, second);
}

Eigen::VectorXd VerticalDisturbanceCharacteristicPolynomial(const PositionGains& gains,
                                                            double payload_mass,
                                                            const LinearModelParameters& model,
                                                            double rate, double leakage) {
  const double kp = gains.kpq.z(), kd = gains.kdq.z();
  const double a = gains.km * model.gravity / (model.quadrotor_mass + payload_mass);
  const double s = leakage;
  return Poly(
      {1.0, s + kd, kp + kd * (s + a + rate), kp * (s + a + rate) + kd * a * s, kp * a * s});
}

std::vector<StabilityCondition> PolynomialHurwitzConditions(const Eigen::VectorXd& p,
                                                            std::string_view block) {
  const int n = static_cast<int>(p.size()) - 1;
  std::vector<StabilityCondition> conditions;
  auto add = [&](std::string name, double value, double scale) {
    StabilityCondition c;
    c.name.reserve(block.size() + 2 + name.size());
    c.name.append(block).append(": ").append(name);
    c.expression = name;
    c.value = value;
    c.scale = scale;
    c.pass = value > kConditionTolerance * scale;
    conditions.push_back(std::move(c));
  };
  for (int i = 1; i <= n; ++i) add(StrFormat("a%d", n - i), p(i), 0.0);
  // Hurwitz matrix H(r, c) = p(2c − r + 1) (0-based), zero outside the coefficients.
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(n, n);
  Eigen::MatrixXd h_abs = Eigen::MatrixXd::Zero(n, n);
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) {
      const int k = 2 * c - r + 1;
      if (k >= 0 && k <= n) {
        h(r, c) = p(k);
        h_abs(r, c) = std::abs(p(k));
      }
    }
  }
  for (int k = 2; k < n; ++k) {
    // The scale bounds the size of the determinant's terms (the permanent of |H_k| is too
    // costly; the product of row norms is an upper bound by Hadamard's inequality).
    double scale = 1.0;
    for (int r = 0; r < k; ++r) scale *= h_abs.block(r, 0, 1, k).norm();
    add(StrFormat("Delta%d", k), h.topLeftCorner(k, k).determinant(), scale);
  }
  return conditions;
}

std::vector<StabilityCondition> DisturbanceAdaptiveConditions(
    const PositionGains& gains, double payload_mass, const LinearModelParameters& model,
    const DisturbanceEstimatorParameters& estimator) {
  std::vector<StabilityCondition> all;
  auto append = [&all](std::vector<StabilityCondition> c) {
    all.insert(all.end(), c.begin(), c.end());
  };
  append(PolynomialHurwitzConditions(HorizontalDisturbanceCharacteristicPolynomial(
                                         XBetaGains(gains), model.cable_length, model.gravity,
                                         estimator.rate.x(), estimator.leakage.x()),
                                     "x-beta-d"));
  append(PolynomialHurwitzConditions(HorizontalDisturbanceCharacteristicPolynomial(
                                         YAlphaGains(gains), model.cable_length, model.gravity,
                                         estimator.rate.y(), estimator.leakage.y()),
                                     "y-alpha-d"));
  append(PolynomialHurwitzConditions(
      VerticalDisturbanceCharacteristicPolynomial(gains, payload_mass, model, estimator.rate.z(),
                                                  estimator.leakage.z()),
      "z-m-d"));
  return all;
}

}  // namespace slung
