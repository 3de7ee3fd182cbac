#include "systems/disturbances/wind_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>

#include "systems/framework/diagram_builder.h"
#include "systems/primitives/vector_log_sink.h"
#include "systems/simulation/simulator.h"

namespace slung {
namespace {

// Short scale lengths (T = L/V = 1 s) so a 2000-s run holds thousands of correlation times.
DrydenParameters TestTurbulence(uint64_t seed) {
  DrydenParameters p;
  p.sigma = Eigen::Vector3d(1.0, 0.8, 0.5);
  p.scale_length = Eigen::Vector3d(5.0, 5.0, 5.0);
  p.airspeed = 5.0;
  p.sample_period = 0.01;
  p.seed = seed;
  return p;
}

TimeSeries Fly(const Eigen::Vector3d& mean, const DrydenParameters& dryden, std::vector<Gust> gusts,
               double horizon, double log_period) {
  DiagramBuilder builder;
  auto* wind = builder.AddSystem<WindModel>(mean, dryden, std::move(gusts));
  auto* log = builder.AddSystem<VectorLogSink>(3, log_period);
  builder.Connect(wind->get_output_port(), log->get_input_port());
  auto diagram = builder.Build();
  SimulatorConfig config;
  config.integrator = SimulatorConfig::Integrator::kRungeKutta4;
  config.rk4_step_size = dryden.sample_period;
  Simulator sim(*diagram, nullptr, config);
  sim.AdvanceTo(horizon);
  return log->FindLog(sim.get_context());
}

TEST(WindModelTest, NormalSamplesAreStandardAndReproducible) {
  double sum = 0, sum2 = 0;
  const int n = 200000;
  for (int k = 0; k < n; ++k) {
    const double x = WindModel::NormalSample(7, 1, k);
    sum += x;
    sum2 += x * x;
  }
  EXPECT_NEAR(sum / n, 0.0, 5.0 / std::sqrt(n));
  EXPECT_NEAR(sum2 / n, 1.0, 0.02);
  EXPECT_EQ(WindModel::NormalSample(7, 1, 123), WindModel::NormalSample(7, 1, 123));
  EXPECT_NE(WindModel::NormalSample(7, 1, 123), WindModel::NormalSample(8, 1, 123));
  EXPECT_NE(WindModel::NormalSample(7, 1, 123), WindModel::NormalSample(7, 2, 123));
}

TEST(WindModelTest, DrydenVarianceAndSpectrumMatchTheModel) {
  const DrydenParameters p = TestTurbulence(42);
  const double dt = 0.05, horizon = 2000.0;
  const TimeSeries run = Fly(Eigen::Vector3d::Zero(), p, {}, horizon, dt);
  const WindModel model(Eigen::Vector3d::Zero(), p);
  const double skip = 20.0;  // let the filters forget their zero initial state
  for (int axis = 0; axis < 3; ++axis) {
    double mean = 0, var = 0;
    int n = 0;
    for (int k = 0; k < run.size(); ++k) {
      if (run.time(k) < skip) continue;
      mean += run.value(k, axis);
      var += run.value(k, axis) * run.value(k, axis);
      ++n;
    }
    mean /= n;
    var = var / n - mean * mean;
    // σ² to within the statistical scatter of ~2000 correlation times (about 5 %).
    std::printf("axis %d var %.4f expected %.4f\n", axis, var, p.sigma[axis] * p.sigma[axis]);
    EXPECT_NEAR(var, p.sigma[axis] * p.sigma[axis], 0.12 * p.sigma[axis] * p.sigma[axis])
        << "axis " << axis;

    // Welch estimate of the one-sided PSD: Hann-windowed 50-s segments.
    const int seg = static_cast<int>(50.0 / dt);
    for (double omega : {0.3, 1.0, 3.0}) {
      double estimate = 0.0;
      int segments = 0;
      for (int start = static_cast<int>(skip / dt); start + seg <= run.size(); start += seg) {
        std::complex<double> sum = 0.0;
        double w2 = 0.0;
        for (int j = 0; j < seg; ++j) {
          const double w = 0.5 - 0.5 * std::cos(2 * std::numbers::pi * j / seg);
          const double t = j * dt;
          sum += w * run.value(start + j, axis) * std::exp(std::complex<double>(0, -omega * t));
          w2 += w * w;
        }
        // Two-sided S(ω) ≈ |Σ w x e^{-iωt} dt|² / (Σ w² dt); one-sided Φ = S/π.
        estimate += std::norm(sum * dt) / (w2 * dt) / std::numbers::pi;
        ++segments;
      }
      estimate /= segments;
      const double expected = model.PowerSpectralDensity(axis, omega);
      std::printf("  omega %.1f psd %.5f expected %.5f\n", omega, estimate, expected);
      EXPECT_NEAR(estimate, expected, 0.25 * expected) << "axis " << axis << " ω " << omega;
    }
  }
}

TEST(WindModelTest, SameSeedSameWindOtherSeedOtherWind) {
  const TimeSeries a = Fly(Eigen::Vector3d(2, 0, 0), TestTurbulence(3), {}, 5.0, 0.1);
  const TimeSeries b = Fly(Eigen::Vector3d(2, 0, 0), TestTurbulence(3), {}, 5.0, 0.1);
  const TimeSeries c = Fly(Eigen::Vector3d(2, 0, 0), TestTurbulence(4), {}, 5.0, 0.1);
  EXPECT_EQ(a.Column(0), b.Column(0));
  EXPECT_NE(a.Column(0), c.Column(0));
}

TEST(WindModelTest, GustHasTheOneMinusCosineShape) {
  Gust gust;
  gust.start = 2.0;
  gust.duration = 4.0;
  gust.amplitude = 3.0;
  gust.direction = Eigen::Vector3d(0, 2, 0);
  const WindModel wind(Eigen::Vector3d(1, 0, 0), DrydenParameters{}, {gust});
  EXPECT_EQ(wind.GustVelocity(1.9), Eigen::Vector3d::Zero());
  EXPECT_EQ(wind.GustVelocity(6.1), Eigen::Vector3d::Zero());
  EXPECT_NEAR(wind.GustVelocity(4.0).y(), 3.0, 1e-12);                         // peak at mid-gust
  EXPECT_NEAR(wind.GustVelocity(3.0).y(), 1.5, 1e-12);                         // half way up
  EXPECT_NEAR(wind.GustVelocity(3.0).y(), wind.GustVelocity(5.0).y(), 1e-12);  // symmetric
  EXPECT_EQ(wind.GustVelocity(3.0).x(), 0.0);
  // Without turbulence the output is mean wind + gust, with no state.
  const TimeSeries run = Fly(Eigen::Vector3d(1, 0, 0), DrydenParameters{}, {gust}, 8.0, 0.5);
  EXPECT_NEAR(run.value(8, 1), 3.0, 1e-12);  // t = 4
  EXPECT_EQ(run.value(8, 0), 1.0);
}

}  // namespace
}  // namespace slung
