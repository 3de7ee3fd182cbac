#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <string>
#include <vector>

#include "systems/framework/leaf_system.h"

namespace slung {

/// A discrete "1-cosine" gust (MIL-F-8785C §3.7.5 shape): between `start` and
/// `start + duration` the wind adds w(t) = (A/2)(1 − cos(2π (t − start)/duration)) along
/// `direction`, rising from 0 to the amplitude A at mid-gust and back to 0.
struct Gust {
  double start = 0.0;      // s
  double duration = 1.0;   // s (twice the MIL gust length d_m divided by the airspeed)
  double amplitude = 1.0;  // m/s
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  // normalised on use
};

/// Dryden turbulence intensities and scale lengths (MIL-F-8785C / MIL-HDBK-1797 forms).
struct DrydenParameters {
  Eigen::Vector3d sigma = Eigen::Vector3d::Zero();  // σ_u, σ_v, σ_w, m/s; zero: no turbulence
  Eigen::Vector3d scale_length = Eigen::Vector3d(200.0, 200.0, 50.0);  // L_u, L_v, L_w, m
  /// Airspeed V that carries the frozen turbulence field past the vehicle (Taylor's
  /// hypothesis), m/s. For a slowly moving quadrotor use the mean wind speed (≥ 1 m/s).
  double airspeed = 5.0;
  double sample_period = 0.01;  // s, white-noise samples (zero-order hold)
  uint64_t seed = 1;
};

/// Wind velocity in the inertial frame: mean wind + Dryden turbulence + discrete gusts.
///
/// Turbulence: white noise n_i (zero-order-held samples of variance π/h drawn
/// from a counter-based generator: sample k of channel i depends only on (seed, i, k), so runs
/// are reproducible and independent of threads) through the Dryden shaping filters
///   H_u(s) = σ_u √(2L_u/(πV)) / (1 + (L_u/V) s),
///   H_v(s) = σ_v √(L_v/(πV)) (1 + √3 (L_v/V) s) / (1 + (L_v/V) s)²,   H_w likewise with L_w,
/// whose outputs have the one-sided PSD Φ(ω) = |H(jω)|² and variance σ². The longitudinal
/// component u is along the mean wind (x if there is none), v across it horizontally, w up.
///
/// Output "wind" (3, m/s), no direct feedthrough. Continuous state: the 5 filter states.
/// Discrete state: the noise sample index and the current 3 samples. Breakpoints: each gust's
/// start and end (the integrator restarts there; LeafSystem::DeclareBreakpoint).
class WindModel final : public LeafSystem {
 public:
  WindModel(const Eigen::Vector3d& mean_wind, const DrydenParameters& dryden,
            std::vector<Gust> gusts = {}, std::string name = "wind");

  /// The standard normal sample k of channel `channel` for `seed`: CounterNormal
  /// (systems/math/counter_random.h, which holds the map of channels in use).
  static double NormalSample(uint64_t seed, int channel, uint64_t k);
  /// The sum of the gusts at time t.
  Eigen::Vector3d GustVelocity(double t) const;
  /// |H(jω)|² of component `axis` (0 u, 1 v, 2 w): the one-sided PSD, (m/s)²/(rad/s).
  double PowerSpectralDensity(int axis, double omega) const;
  const DrydenParameters& dryden() const { return dryden_; }

 private:
  void DoCalcTimeDerivatives(const Context& context,
                             Eigen::Ref<Eigen::VectorXd> derivatives) const override;
  void DrawNoise(const Context& context, Eigen::VectorXd* next) const;
  void CalcWind(const Context& context, Eigen::VectorXd* out) const;
  Eigen::Vector3d Turbulence(const Context& context) const;

  Eigen::Vector3d mean_wind_;
  DrydenParameters dryden_;
  std::vector<Gust> gusts_;
  Eigen::Matrix3d axes_;  // columns: u, v, w directions in the inertial frame
  bool turbulent_;
};

}  // namespace slung
