#pragma once

#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "systems/framework/time_series.h"

namespace slung {

/// Settings of ComputeRunMetrics. Definitions of every metric: docs/analysis.md.
struct MetricsOptions {
  /// True payload mass m_p, kg; without it the mass-estimate errors are NaN.
  double payload_mass = std::numeric_limits<double>::quiet_NaN();
  /// Length N of the final window for the steady-state error, residual swing and steady
  /// chattering, s. Shortened to the run's length if the run is shorter.
  double steady_window = 2.0;
  /// Settling band as a fraction of the peak position-error norm (2 % by default).
  double settling_fraction = 0.02;
  /// Absolute settling band, m; replaces the fraction when positive.
  double settling_band = 0.0;
};

/// Error integrals of one channel e(t) over the run [t0, T].
struct ChannelMetrics {
  double iae = 0.0;                 ///< ∫|e| dt
  double ise = 0.0;                 ///< ∫e² dt
  double itae = 0.0;                ///< ∫(t − t0)|e| dt
  double peak = 0.0;                ///< max |e| over the samples
  double steady_state_error = 0.0;  ///< (1/N)∫e dt over the last N s (signed mean)
  double final_error = 0.0;         ///< e(T)
};

/// Performance metrics of one logged closed-loop run (units: m, rad, s, N, N·m, kg).
struct RunMetrics {
  double t_begin = 0.0;
  double t_end = 0.0;
  double steady_window = 0.0;  ///< N actually used, s

  // Errors e = p − p_d per axis and the swing angles α, β (reference 0).
  ChannelMetrics x, y, z, alpha, beta;

  // Position error norm ‖e_p‖.
  double position_iae = 0.0;                 ///< ∫‖e_p‖ dt, m·s
  double steady_state_position_error = 0.0;  ///< (1/N)∫‖e_p‖ dt over the last N s, m
  double settling_band = 0.0;                ///< band radius b used, m
  /// First time (from t0) after which ‖e_p‖ stays ≤ b; +inf if it is outside at T.
  double settling_time = 0.0;
  bool settled = false;
  /// Largest travel past the target along the initial error direction, m (0 if none; NaN if
  /// the initial error is zero), and as a percentage of the initial error norm.
  double overshoot = 0.0;
  double overshoot_percent = 0.0;

  // Cable angle from the vertical γ = acos(cos α cos β).
  double peak_swing = 0.0;      ///< max γ, rad
  double residual_swing = 0.0;  ///< max γ over the last N s, rad

  double thrust_effort = 0.0;  ///< ∫f² dt, N²·s (NaN without a "thrust" column)
  double torque_effort = 0.0;  ///< ∫‖τ‖² dt, N²·m²·s (NaN without tau_x..tau_z)

  double final_mass_estimate = 0.0;  ///< m̂(T), kg (NaN without "m_hat")
  double mass_error = 0.0;           ///< |m̂(T) − m_p|, kg
  double relative_mass_error = 0.0;  ///< |m̂(T) − m_p| / m_p

  /// Chattering index of the thrust: total variation Σ|f_{k+1} − f_k| per second over the run,
  /// and over the last N s only (where a smooth converged controller gives ≈ 0), N/s.
  double thrust_variation_rate = 0.0;
  double steady_thrust_variation_rate = 0.0;
};

/// IAE ratios η = ∫|e_a| dt / ∫|e_b| dt (paper eq. 95) per channel, run a over run b.
struct IaeRatios {
  double x = 0.0, y = 0.0, z = 0.0, alpha = 0.0, beta = 0.0;
};

/// Columns e_x, e_y, e_z (p − p_d), alpha, beta, e_norm of a run with the CLI's trajectory.csv
/// columns (at least x, y, z, x_d, y_d, z_d, alpha, beta). Throws std::out_of_range naming a
/// missing column.
TimeSeries TrackingErrors(const TimeSeries& run);

/// Metrics of a run with the CLI's trajectory.csv columns. Optional columns (thrust,
/// tau_x..tau_z, m_hat) give NaN metrics when absent. Throws std::invalid_argument for fewer
/// than two samples or bad options.
RunMetrics ComputeRunMetrics(const TimeSeries& run, const MetricsOptions& options = {});

/// η of run `a` over run `b`. The runs must cover the same horizon (first and last times equal
/// within 1e-9·max(1, |t|)), else std::invalid_argument. With `common_step` > 0 both runs are
/// first resampled onto UniformGrid(t0, T, common_step); with 0 (default) each IAE is the exact
/// integral of its run's piecewise-linear interpolant, which equals resampling both onto the
/// union of their grids (inserting points on a linear segment does not change its integral).
IaeRatios ComputeIaeRatios(const TimeSeries& a, const TimeSeries& b, double common_step = 0.0);

/// Total variation Σ|x_{k+1} − x_k| of the piecewise-linear interpolant over [t_begin, t_end].
double TotalVariation(const std::vector<double>& t, const Eigen::Ref<const Eigen::VectorXd>& x,
                      double t_begin = -1e300, double t_end = 1e300);

/// First time t_s − t[0] after which |x| (or a norm channel) stays within `band`: the last
/// outward crossing, located by linear interpolation; 0 if always inside; +inf if outside at
/// the end.
double SettlingTime(const std::vector<double>& t, const Eigen::Ref<const Eigen::VectorXd>& x,
                    double band);

void to_json(nlohmann::json& j, const ChannelMetrics& m);
void to_json(nlohmann::json& j, const RunMetrics& m);
void to_json(nlohmann::json& j, const IaeRatios& r);

}  // namespace slung
