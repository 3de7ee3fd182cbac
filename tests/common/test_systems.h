#pragma once

// Small systems with known analytic behaviour, shared by the framework tests and benchmarks.

#include <cmath>

#include "systems/framework/leaf_system.h"

namespace slung::test {

/// ẋ = u, y = x (a pure integrator block).
class IntegratorBlock final : public LeafSystem {
 public:
  IntegratorBlock(int size, double initial, std::string name) : LeafSystem(std::move(name)) {
    DeclareContinuousState(Eigen::VectorXd::Constant(size, initial));
    DeclareVectorInputPort("u", size);
    DeclareVectorOutputPort("y", size, &IntegratorBlock::CalcY, DirectFeedthrough::kNo);
  }

 private:
  void DoCalcTimeDerivatives(const Context& c, Eigen::Ref<Eigen::VectorXd> d) const override {
    d = get_input_port(0).Eval(c);
  }
  void CalcY(const Context& c, Eigen::VectorXd* y) const { *y = c.get_continuous_state(); }
};

/// Mass–spring–damper m ẍ + c ẋ + k x = u with state [x, v]; output "state" (no feedthrough).
class SpringMass final : public LeafSystem {
 public:
  SpringMass(double m, double c, double k, double x0, double v0, std::string name = "mass")
      : LeafSystem(std::move(name)), m_(m), c_(c), k_(k) {
    DeclareContinuousState(Eigen::Vector2d(x0, v0));
    DeclareVectorInputPort("force", 1);
    DeclareVectorOutputPort("state", 2, &SpringMass::CalcState, DirectFeedthrough::kNo);
  }

 private:
  void DoCalcTimeDerivatives(const Context& ctx, Eigen::Ref<Eigen::VectorXd> d) const override {
    const auto x = ctx.get_continuous_state();
    d[0] = x[1];
    d[1] = (get_input_port(0).Eval(ctx)[0] - c_ * x[1] - k_ * x[0]) / m_;
  }
  void CalcState(const Context& ctx, Eigen::VectorXd* y) const { *y = ctx.get_continuous_state(); }
  double m_, c_, k_;
};

/// The same oscillator with the feedback force u = -K [x, v] written as one leaf.
class ClosedLoopSpringMass final : public LeafSystem {
 public:
  ClosedLoopSpringMass(double m, double c, double k, double kp, double kd, double x0, double v0)
      : LeafSystem("closed_loop"), m_(m), c_(c), k_(k), kp_(kp), kd_(kd) {
    DeclareContinuousState(Eigen::Vector2d(x0, v0));
  }

 private:
  void DoCalcTimeDerivatives(const Context& ctx, Eigen::Ref<Eigen::VectorXd> d) const override {
    const auto x = ctx.get_continuous_state();
    const double u = -kp_ * x[0] - kd_ * x[1];
    d[0] = x[1];
    d[1] = (u - c_ * x[1] - k_ * x[0]) / m_;
  }
  double m_, c_, k_, kp_, kd_;
};

/// Analytic position of an underdamped m ẍ + c ẋ + k x = 0 from (x0, v0).
inline double DampedOscillatorPosition(double m, double c, double k, double x0, double v0,
                                       double t) {
  const double wn = std::sqrt(k / m);
  const double zeta = c / (2.0 * std::sqrt(k * m));
  const double wd = wn * std::sqrt(1.0 - zeta * zeta);
  const double a = x0;
  const double b = (v0 + zeta * wn * x0) / wd;
  return std::exp(-zeta * wn * t) * (a * std::cos(wd * t) + b * std::sin(wd * t));
}

}  // namespace slung::test
