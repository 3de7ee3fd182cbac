#pragma once

#include <Eigen/Dense>
#include <vector>

#include "systems/framework/time_series.h"

namespace slung {

/// What is integrated by IntegrateChannel: x, |x|, x² or t·|x| of the sampled signal x(t).
enum class Integrand { kValue, kAbs, kSquare, kTimeAbs };

/// Uniform grid t0, t0 + dt, ..., ending exactly at t1. The last step is shortened if
/// (t1 - t0) / dt is not an integer (a remainder below 1e-9·dt is absorbed instead, so a grid
/// never gets a sliver step from rounding). Throws std::invalid_argument unless dt > 0, t1 >= t0.
std::vector<double> UniformGrid(double t0, double t1, double dt);

/// Value of `column` at time `t`, linearly interpolated between samples. Where several samples
/// share a time (an event logged twice) the last one is used, so the signal is right-continuous.
/// Throws std::out_of_range if `t` lies outside [first time, last time] (beyond a tolerance of
/// 1e-9·max(1, |t|)) or the series is empty.
double Interpolate(const TimeSeries& series, int column, double t);

/// All columns of `series` resampled onto `grid` (non-decreasing) by linear interpolation, with
/// the same labels. Throws like Interpolate if the grid leaves the series' time span.
TimeSeries Resample(const TimeSeries& series, const std::vector<double>& grid);

/// Resampled onto UniformGrid(first time, last time, dt).
TimeSeries ResampleUniform(const TimeSeries& series, double dt);

/// Trapezoidal rule ∫ y dt over the samples (t_k, y_k); 0 for fewer than two samples.
/// Throws std::invalid_argument if the sizes differ.
double Trapezoid(const std::vector<double>& t, const Eigen::Ref<const Eigen::VectorXd>& y);

/// ∫_{t_begin}^{t_end} f(t, x(t)) dt with x the piecewise-linear interpolant of the samples and
/// f selected by `integrand`. Each segment is integrated exactly for that interpolant: for
/// kValue this is the trapezoidal rule; for kAbs and kTimeAbs a segment where x changes sign is
/// split at its zero crossing (the plain trapezoid of |x_k| would overestimate it); kSquare
/// uses h(a² + ab + b²)/3. The result is therefore exact for piecewise-linear signals and has
/// O(h²) error for smooth ones. The bounds default to the whole series and are clipped to it.
double IntegrateSamples(const std::vector<double>& t, const Eigen::Ref<const Eigen::VectorXd>& x,
                        Integrand integrand = Integrand::kValue);
double IntegrateChannel(const TimeSeries& series, int column,
                        Integrand integrand = Integrand::kValue, double t_begin = -1e300,
                        double t_end = 1e300);

/// IntegrateSamples restricted to [t_begin, t_end] (clipped to the samples' span), with the
/// partial end segments taken from the linear interpolant.
double IntegrateSamplesBetween(const std::vector<double>& t,
                               const Eigen::Ref<const Eigen::VectorXd>& x, Integrand integrand,
                               double t_begin, double t_end);

}  // namespace slung
