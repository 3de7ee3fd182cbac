#include "analysis/metrics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/time_series_math.h"

namespace slung {
namespace {

constexpr double kPi = std::numbers::pi;

const std::vector<std::string>& TrajectoryLabels() {
  static const std::vector<std::string> labels = {
      "x",         "y",        "z",     "vx",      "vy",    "vz",   "alpha", "beta",
      "alpha_dot", "beta_dot", "qw",    "qx",      "qy",    "qz",   "wx",    "wy",
      "wz",        "thrust",   "tau_x", "tau_y",   "tau_z", "fe_x", "fe_y",  "fe_z",
      "xl",        "yl",       "zl",    "tension", "m_hat", "x_d",  "y_d",   "z_d"};
  return labels;
}

using Signals = std::map<std::string, double>;

// A run in the CLI's trajectory.csv layout; columns not set by `f` are zero.
TimeSeries MakeRun(const std::vector<double>& grid, const std::function<Signals(double)>& f,
                   std::vector<std::string> labels = TrajectoryLabels()) {
  TimeSeries run(static_cast<int>(labels.size()), labels);
  for (double t : grid) {
    Eigen::VectorXd row = Eigen::VectorXd::Zero(run.width());
    for (const auto& [label, value] : f(t)) row[run.ColumnIndex(label)] = value;
    run.Append(t, row);
  }
  return run;
}

TEST(MetricsTest, ExponentialErrorMatchesAnalyticIntegrals) {
  const double T = 6.0, N = 2.0;
  // p = p_d + (e^{-t}, 0, 0) with p_d = (1, 1, 1).
  const TimeSeries run = MakeRun(UniformGrid(0.0, T, 1e-3), [](double t) {
    return Signals{{"x", 1.0 + std::exp(-t)},
                   {"y", 1.0},
                   {"z", 1.0},
                   {"x_d", 1.0},
                   {"y_d", 1.0},
                   {"z_d", 1.0}};
  });
  const RunMetrics m = ComputeRunMetrics(run, {.steady_window = N});
  EXPECT_NEAR(m.x.iae, 1.0 - std::exp(-T), 1e-7);
  EXPECT_NEAR(m.x.ise, 0.5 * (1.0 - std::exp(-2.0 * T)), 1e-7);
  EXPECT_NEAR(m.x.itae, 1.0 - (1.0 + T) * std::exp(-T), 1e-7);
  EXPECT_NEAR(m.x.peak, 1.0, 1e-15);
  EXPECT_NEAR(m.x.steady_state_error, (std::exp(-(T - N)) - std::exp(-T)) / N, 1e-8);
  EXPECT_NEAR(m.x.final_error, std::exp(-T), 1e-12);
  EXPECT_EQ(m.y.iae, 0.0);
  EXPECT_EQ(m.alpha.iae, 0.0);
  EXPECT_NEAR(m.position_iae, m.x.iae, 1e-12);
  // 2 % of the initial (= peak) error: e^{-t_s} = 0.02.
  EXPECT_NEAR(m.settling_band, 0.02, 1e-15);
  EXPECT_TRUE(m.settled);
  EXPECT_NEAR(m.settling_time, std::log(50.0), 1e-6);
  EXPECT_EQ(m.overshoot, 0.0);  // e^{-t} never crosses the target
  EXPECT_EQ(m.peak_swing, 0.0);
}

TEST(MetricsTest, UnderdampedStepOvershootAndSettling) {
  const double zeta = 0.2, w = 2.0, wd = w * std::sqrt(1.0 - zeta * zeta);
  // Unit-step response of ẍ + 2ζωẋ + ω²x = ω² along the diagonal from 0 to (1, 1, 1).
  auto response = [&](double t) {
    return 1.0 - std::exp(-zeta * w * t) *
                     (std::cos(wd * t) + zeta / std::sqrt(1.0 - zeta * zeta) * std::sin(wd * t));
  };
  const double T = 15.0;
  const TimeSeries run = MakeRun(UniformGrid(0.0, T, 1e-3), [&](double t) {
    const double s = response(t);
    return Signals{{"x", s}, {"y", s}, {"z", s}, {"x_d", 1.0}, {"y_d", 1.0}, {"z_d", 1.0}};
  });
  const RunMetrics m = ComputeRunMetrics(run);
  const double expected_overshoot = std::exp(-zeta * kPi / std::sqrt(1.0 - zeta * zeta));
  EXPECT_NEAR(m.overshoot_percent, 100.0 * expected_overshoot, 1e-4);
  EXPECT_NEAR(m.overshoot, std::sqrt(3.0) * expected_overshoot, 1e-6);

  // Independent settling time: scan the analytic ‖e‖ = √3 |1 − s(t)| backwards on a fine grid.
  const double band = 0.02 * std::sqrt(3.0);
  double t_settle = 0.0;
  for (double t = T; t >= 0.0; t -= 1e-6) {
    if (std::sqrt(3.0) * std::abs(1.0 - response(t)) > band) {
      t_settle = t;
      break;
    }
  }
  EXPECT_NEAR(m.settling_band, band, 1e-12);
  EXPECT_NEAR(m.settling_time, t_settle, 1e-5);
}

TEST(MetricsTest, NotSettledAndAbsoluteBand) {
  const TimeSeries run = MakeRun(UniformGrid(0.0, 4.0, 0.01), [](double t) {
    return Signals{{"z", 1.0 + 0.1 * std::cos(3.0 * t)}, {"z_d", 1.0}};
  });
  const RunMetrics m = ComputeRunMetrics(run);
  EXPECT_FALSE(m.settled);
  EXPECT_TRUE(std::isinf(m.settling_time));
  const RunMetrics loose = ComputeRunMetrics(run, {.settling_band = 0.2});
  EXPECT_TRUE(loose.settled);
  EXPECT_EQ(loose.settling_time, 0.0);
  EXPECT_EQ(nlohmann::json(m)["position"]["settled"], false);
  EXPECT_EQ(nlohmann::json::parse(nlohmann::json(m).dump())["position"]["settling_time"], nullptr);
}

TEST(MetricsTest, SwingPeakAndResidual) {
  const double T = 5.0, N = 1.5;
  const TimeSeries run = MakeRun(UniformGrid(0.0, T, 1e-3), [](double t) {
    return Signals{{"alpha", 0.3 * std::exp(-t)}, {"beta", -0.2 * std::exp(-t)}};
  });
  const RunMetrics m = ComputeRunMetrics(run, {.steady_window = N});
  auto gamma = [](double t) {
    return std::acos(std::cos(0.3 * std::exp(-t)) * std::cos(0.2 * std::exp(-t)));
  };
  EXPECT_NEAR(m.peak_swing, gamma(0.0), 1e-12);
  // γ decreases, so its maximum over [T − N, T] is at the window start (a grid point here).
  EXPECT_NEAR(m.residual_swing, gamma(T - N), 1e-9);
  // The cable angle of small swings is ≈ √(α² + β²).
  EXPECT_NEAR(m.peak_swing, std::hypot(0.3, 0.2), 2e-3);
  EXPECT_NEAR(m.alpha.iae, 0.3 * (1.0 - std::exp(-T)), 1e-7);
  EXPECT_NEAR(m.beta.steady_state_error, -0.2 * (std::exp(-(T - N)) - std::exp(-T)) / N, 1e-8);
}

TEST(MetricsTest, EffortAndChatteringOfKnownSignals) {
  const double T = 10.0, N = 2.0, f0 = 14.7, a = 0.5, w = 2.0 * kPi * 5.0;  // 5 Hz
  const TimeSeries run = MakeRun(UniformGrid(0.0, T, 1e-4), [&](double t) {
    // Smooth hover thrust, then chattering in the last N seconds only.
    const double f = t < T - N ? f0 : f0 + a * std::sin(w * (t - (T - N)));
    return Signals{{"thrust", f}, {"tau_x", 1.0}, {"tau_y", 2.0}, {"tau_z", -2.0}};
  });
  const RunMetrics m = ComputeRunMetrics(run, {.steady_window = N});
  // ∫f² = f0² T + a² N / 2 (whole periods of the sine).
  EXPECT_NEAR(m.thrust_effort, f0 * f0 * T + a * a * N / 2.0, 1e-5);
  EXPECT_NEAR(m.torque_effort, 9.0 * T, 1e-9);
  // Total variation of a sin over whole periods: 4a per period → 2aω/π per second.
  const double rate = 2.0 * a * w / kPi;
  EXPECT_NEAR(m.steady_thrust_variation_rate, rate, 1e-3 * rate);
  EXPECT_NEAR(m.thrust_variation_rate, rate * N / T, 1e-3 * rate);

  const TimeSeries smooth = MakeRun(UniformGrid(0.0, T, 1e-2), [&](double t) {
    return Signals{{"thrust", f0 + 0.3 * (1.0 - std::exp(-t))}};
  });
  const RunMetrics s = ComputeRunMetrics(smooth, {.steady_window = N});
  // Monotone signal: total variation is its net change.
  EXPECT_NEAR(s.thrust_variation_rate * T, 0.3 * (1.0 - std::exp(-T)), 1e-12);
  EXPECT_LT(s.steady_thrust_variation_rate, 1e-3);
}

TEST(MetricsTest, TotalVariationCountsJumpsAndClipsWindows) {
  const std::vector<double> t = {0.0, 1.0, 1.0, 3.0};
  const Eigen::Vector4d x(0.0, 2.0, -1.0, 1.0);
  EXPECT_DOUBLE_EQ(TotalVariation(t, x), 2.0 + 3.0 + 2.0);
  EXPECT_DOUBLE_EQ(TotalVariation(t, x, 0.5, 2.0), 1.0 + 3.0 + 1.0);
  EXPECT_DOUBLE_EQ(TotalVariation(t, x, 1.5, 3.0), 1.5);
}

TEST(MetricsTest, MassEstimateErrors) {
  const TimeSeries run = MakeRun(UniformGrid(0.0, 3.0, 0.01), [](double t) {
    return Signals{{"m_hat", 0.9 * (1.0 - std::exp(-3.0 * t))}};
  });
  const RunMetrics m = ComputeRunMetrics(run, {.payload_mass = 1.0});
  EXPECT_NEAR(m.final_mass_estimate, 0.9 * (1.0 - std::exp(-9.0)), 1e-12);
  EXPECT_NEAR(m.mass_error, 1.0 - m.final_mass_estimate, 1e-12);
  EXPECT_NEAR(m.relative_mass_error, m.mass_error, 1e-12);
  const RunMetrics unknown = ComputeRunMetrics(run);
  EXPECT_TRUE(std::isnan(unknown.mass_error));
  EXPECT_TRUE(std::isnan(unknown.relative_mass_error));
}

TEST(MetricsTest, OptionalColumnsAbsentGiveNaNRequiredColumnsThrow) {
  const std::vector<std::string> minimal = {"x", "y", "z", "x_d", "y_d", "z_d", "alpha", "beta"};
  const TimeSeries run = MakeRun(
      UniformGrid(0.0, 1.0, 0.1),
      [](double t) {
        return Signals{{"x", t}};
      },
      minimal);
  const RunMetrics m = ComputeRunMetrics(run);
  EXPECT_TRUE(std::isnan(m.thrust_effort));
  EXPECT_TRUE(std::isnan(m.torque_effort));
  EXPECT_TRUE(std::isnan(m.final_mass_estimate));
  EXPECT_TRUE(std::isnan(m.overshoot));  // zero initial error: no direction to overshoot along
  EXPECT_NEAR(m.x.iae, 0.5, 1e-12);

  const TimeSeries incomplete =
      MakeRun(UniformGrid(0.0, 1.0, 0.1), [](double) { return Signals{}; }, {"x", "y", "z"});
  EXPECT_THROW(ComputeRunMetrics(incomplete), std::out_of_range);
  EXPECT_THROW(ComputeRunMetrics(MakeRun({0.0}, [](double) { return Signals{}; })),
               std::invalid_argument);
  EXPECT_THROW(ComputeRunMetrics(run, {.steady_window = 0.0}), std::invalid_argument);
}

TEST(IaeRatioTest, RunAgainstItselfIsExactlyOne) {
  const TimeSeries run = MakeRun(UniformGrid(0.0, 20.0, 0.01), [](double t) {
    return Signals{{"x", std::sin(t)},
                   {"y", std::cos(2.0 * t)},
                   {"z", std::exp(-t)},
                   {"alpha", 0.1 * std::sin(3.0 * t)},
                   {"beta", -0.05 * std::cos(t)}};
  });
  const IaeRatios eta = ComputeIaeRatios(run, run);
  EXPECT_EQ(eta.x, 1.0);
  EXPECT_EQ(eta.y, 1.0);
  EXPECT_EQ(eta.z, 1.0);
  EXPECT_EQ(eta.alpha, 1.0);
  EXPECT_EQ(eta.beta, 1.0);
  const nlohmann::json j = eta;
  EXPECT_EQ(j["alpha"], 1.0);
}

TEST(IaeRatioTest, ScaledErrorsGiveTheScaleOnDifferentGrids) {
  auto signals = [](double scale) {
    return [scale](double t) {
      return Signals{{"x", scale * std::sin(t)},
                     {"x_d", 0.0},
                     {"y", 1.0 + scale * std::exp(-t)},
                     {"y_d", 1.0},
                     {"z", scale * std::cos(t)},
                     {"alpha", scale * 0.1 * std::sin(2.0 * t)},
                     {"beta", scale * 0.2 * std::exp(-0.5 * t)}};
    };
  };
  const TimeSeries b = MakeRun(UniformGrid(0.0, 10.0, 2e-3), signals(1.0));
  // Same grid: exactly the scale (up to rounding).
  const IaeRatios same = ComputeIaeRatios(MakeRun(UniformGrid(0.0, 10.0, 2e-3), signals(0.5)), b);
  EXPECT_NEAR(same.x, 0.5, 1e-14);
  EXPECT_NEAR(same.beta, 0.5, 1e-14);
  // Different grids: both IAEs are O(h²)-accurate integrals of the same |e|.
  const TimeSeries a = MakeRun(UniformGrid(0.0, 10.0, 1.3e-3), signals(0.5));
  for (double step : {0.0, 1e-3}) {
    const IaeRatios eta = ComputeIaeRatios(a, b, step);
    for (double r : {eta.x, eta.y, eta.z, eta.alpha, eta.beta}) EXPECT_NEAR(r, 0.5, 1e-5);
  }
}

TEST(IaeRatioTest, ResamplingOntoUnionGridLeavesIaeUnchanged) {
  const TimeSeries a = MakeRun(UniformGrid(0.0, 5.0, 0.07), [](double t) {
    return Signals{{"x", std::sin(3.0 * t)}};
  });
  std::vector<double> union_grid = a.times();
  for (double t : UniformGrid(0.0, 5.0, 0.011)) union_grid.push_back(t);
  std::sort(union_grid.begin(), union_grid.end());
  union_grid.erase(std::unique(union_grid.begin(), union_grid.end()), union_grid.end());
  const TimeSeries resampled = Resample(a, union_grid);
  EXPECT_NEAR(ComputeRunMetrics(resampled).x.iae, ComputeRunMetrics(a).x.iae, 1e-13);
}

TEST(IaeRatioTest, DifferentHorizonsThrow) {
  auto zero = [](double) { return Signals{{"x", 1.0}}; };
  const TimeSeries a = MakeRun(UniformGrid(0.0, 10.0, 0.01), zero);
  const TimeSeries b = MakeRun(UniformGrid(0.0, 9.0, 0.01), zero);
  const TimeSeries c = MakeRun(UniformGrid(0.5, 10.0, 0.01), zero);
  EXPECT_THROW(ComputeIaeRatios(a, b), std::invalid_argument);
  EXPECT_THROW(ComputeIaeRatios(a, c), std::invalid_argument);
  EXPECT_NO_THROW(ComputeIaeRatios(a, a));
}

TEST(MetricsTest, JsonHasEverySection) {
  const TimeSeries run = MakeRun(UniformGrid(0.0, 3.0, 0.01), [](double t) {
    return Signals{{"x", std::exp(-t)}, {"thrust", 15.0}, {"m_hat", 0.5}};
  });
  const nlohmann::json j = ComputeRunMetrics(run, {.payload_mass = 0.5});
  for (const char* key :
       {"horizon", "channels", "position", "swing", "effort", "mass", "chattering"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_NEAR(j["channels"]["x"]["iae"].get<double>(), 1.0 - std::exp(-3.0), 1e-4);
  EXPECT_EQ(j["mass"]["error"], 0.0);
}

}  // namespace
}  // namespace slung
