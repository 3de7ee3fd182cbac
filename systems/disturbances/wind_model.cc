#include "systems/disturbances/wind_model.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "systems/math/counter_random.h"

namespace slung {

double WindModel::NormalSample(uint64_t seed, int channel, uint64_t k) {
  return CounterNormal(seed, channel, k);
}

WindModel::WindModel(const Eigen::Vector3d& mean_wind, const DrydenParameters& dryden,
                     std::vector<Gust> gusts, std::string name)
    : LeafSystem(std::move(name)),
      mean_wind_(mean_wind),
      dryden_(dryden),
      gusts_(std::move(gusts)),
      turbulent_(dryden.sigma.maxCoeff() > 0.0) {
  if (!mean_wind.allFinite()) throw std::invalid_argument("wind: mean wind must be finite");
  if ((dryden.sigma.array() < 0.0).any() || !dryden.sigma.allFinite()) {
    throw std::invalid_argument("wind: turbulence intensities must be >= 0 and finite");
  }
  if ((dryden.scale_length.array() <= 0.0).any() || !dryden.scale_length.allFinite()) {
    throw std::invalid_argument("wind: scale lengths must be > 0");
  }
  if (!(dryden.airspeed > 0.0) || !(dryden.sample_period > 0.0)) {
    throw std::invalid_argument("wind: airspeed and sample period must be > 0");
  }
  for (auto& g : gusts_) {
    if (!(g.duration > 0.0) || g.direction.norm() == 0.0 || !std::isfinite(g.amplitude)) {
      throw std::invalid_argument("wind: a gust needs duration > 0 and a direction");
    }
    g.direction.normalize();
    // A gust can start while everything rests in equilibrium, where an error-controlled step
    // would pass over the whole gust unseen.
    DeclareBreakpoint(g.start);
    DeclareBreakpoint(g.start + g.duration);
  }
  // Turbulence axes: u along the mean wind's horizontal direction (x if calm), w up.
  Eigen::Vector3d u(mean_wind.x(), mean_wind.y(), 0.0);
  u = u.norm() > 1e-9 ? u.normalized() : Eigen::Vector3d::UnitX();
  axes_.col(0) = u;
  axes_.col(2) = Eigen::Vector3d::UnitZ();
  axes_.col(1) = axes_.col(2).cross(u);
  if (turbulent_) {
    DeclareContinuousState(Eigen::VectorXd::Zero(5));
    Eigen::VectorXd noise(4);
    noise << 0.0, NormalSample(dryden.seed, 0, 0), NormalSample(dryden.seed, 1, 0),
        NormalSample(dryden.seed, 2, 0);
    DeclareDiscreteState(noise);
    DeclarePeriodicDiscreteUpdateEvent(dryden.sample_period, dryden.sample_period,
                                       &WindModel::DrawNoise);
  }
  DeclareVectorOutputPort("wind", 3, &WindModel::CalcWind, DirectFeedthrough::kNo);
}

void WindModel::DrawNoise(const Context& context, Eigen::VectorXd* next) const {
  const uint64_t k = static_cast<uint64_t>((*next)[0]) + 1;
  (*next)[0] = static_cast<double>(k);
  for (int i = 0; i < 3; ++i) (*next)[1 + i] = NormalSample(dryden_.seed, i, k);
  (void)context;
}

// States: x0 (u filter), x1, x2 (v filter, two poles), x3, x4 (w filter).
void WindModel::DoCalcTimeDerivatives(const Context& context,
                                      Eigen::Ref<Eigen::VectorXd> derivatives) const {
  const auto x = context.get_continuous_state();
  const Eigen::VectorXd& d = context.get_discrete_state();
  // Held samples of variance π/h approximate white noise of autocorrelation π δ(τ): the input
  // whose filtered output has the one-sided PSD |H(jω)|² (so ∫₀^∞ Φ dω = σ²).
  const double scale = std::sqrt(std::numbers::pi / dryden_.sample_period);
  const double V = dryden_.airspeed;
  const double au = V / dryden_.scale_length[0];
  derivatives[0] = au * (-x[0] + scale * d[1]);
  for (int axis = 1; axis <= 2; ++axis) {
    const double a = V / dryden_.scale_length[axis];
    const int i = 2 * axis - 1;  // 1 or 3
    // (1 + T s)^-2 as two first-order stages, T = L/V.
    derivatives[i] = a * (-x[i] + scale * d[1 + axis]);
    derivatives[i + 1] = a * (-x[i + 1] + x[i]);
  }
}

Eigen::Vector3d WindModel::Turbulence(const Context& context) const {
  if (!turbulent_) return Eigen::Vector3d::Zero();
  const auto x = context.get_continuous_state();
  const double V = dryden_.airspeed;
  const double pi = std::numbers::pi;
  Eigen::Vector3d t;
  const double lu = dryden_.scale_length[0];
  t[0] = dryden_.sigma[0] * std::sqrt(2.0 * lu / (pi * V)) * x[0];
  for (int axis = 1; axis <= 2; ++axis) {
    const double l = dryden_.scale_length[axis];
    const double T = l / V;
    const int i = 2 * axis - 1;
    // y = K (1 + √3 T s) z with z = x[i+1] the output of (1 + T s)^-2; T ż = x[i] − z.
    const double z = x[i + 1];
    const double z_dot = (x[i] - z) / T;
    t[axis] = dryden_.sigma[axis] * std::sqrt(l / (pi * V)) * (z + std::sqrt(3.0) * T * z_dot);
  }
  return axes_ * t;
}

Eigen::Vector3d WindModel::GustVelocity(double t) const {
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
  for (const auto& g : gusts_) {
    if (t <= g.start || t >= g.start + g.duration) continue;
    w += 0.5 * g.amplitude * (1.0 - std::cos(2.0 * std::numbers::pi * (t - g.start) / g.duration)) *
         g.direction;
  }
  return w;
}

double WindModel::PowerSpectralDensity(int axis, double omega) const {
  const double V = dryden_.airspeed, pi = std::numbers::pi;
  const double l = dryden_.scale_length[axis], s2 = dryden_.sigma[axis] * dryden_.sigma[axis];
  const double r = (l * omega / V) * (l * omega / V);
  if (axis == 0) return s2 * 2.0 * l / (pi * V) / (1.0 + r);
  return s2 * l / (pi * V) * (1.0 + 3.0 * r) / ((1.0 + r) * (1.0 + r));
}

void WindModel::CalcWind(const Context& context, Eigen::VectorXd* out) const {
  *out = mean_wind_ + Turbulence(context) + GustVelocity(context.get_time());
}

}  // namespace slung
