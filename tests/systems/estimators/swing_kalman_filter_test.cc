#include "systems/estimators/swing_kalman_filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include "systems/framework/diagram_builder.h"
#include "systems/math/counter_random.h"
#include "systems/math/so3.h"
#include "systems/plant/quadrotor_slung_load_plant.h"
#include "systems/plant/slung_load_dynamics.h"
#include "systems/plant/slung_load_state.h"
#include "systems/primitives/constant_vector_source.h"
#include "systems/primitives/gain.h"
#include "systems/primitives/vector_log_sink.h"
#include "systems/sensors/state_sensor.h"
#include "systems/simulation/simulator.h"
#include "tests/common/allocation_counter.h"

namespace slung {
namespace {

using Eigen::Matrix2d;
using Eigen::Vector2d;
using Eigen::Vector3d;
using Eigen::Vector4d;
using Eigen::VectorXd;
using S = SlungLoadState;

// Independent discretisation by Van Loan's method (C. F. Van Loan, "Computing integrals
// involving the matrix exponential", IEEE TAC 1978) with Eigen's matrix exponential.
SwingKalmanFilter::Discretization VanLoan(double omega_sq, double h, double q) {
  Matrix2d a;
  a << 0.0, 1.0, -omega_sq, 0.0;
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  m.topLeftCorner<2, 2>() = a;
  m(1, 2) = 1.0;  // input enters γ̈
  const Eigen::Matrix3d em = (m * h).exp();
  Eigen::Matrix4d v = Eigen::Matrix4d::Zero();
  v.topLeftCorner<2, 2>() = -a;
  v(1, 3) = q;  // G q Gᵀ with G = e2
  v.bottomRightCorner<2, 2>() = a.transpose();
  const Eigen::Matrix4d ev = (v * h).exp();
  SwingKalmanFilter::Discretization d;
  d.phi = em.topLeftCorner<2, 2>();
  d.gamma = em.block<2, 1>(0, 2);
  d.q = ev.bottomRightCorner<2, 2>().transpose() * ev.topRightCorner<2, 2>();
  return d;
}

TEST(SwingKalmanFilterTest, DiscretizationMatchesVanLoanOnBothBranchesAndAtTheSwitch) {
  const double h = 0.1;
  // ω²h² = y: series branch |y| ≤ 1, trigonometric and hyperbolic beyond, and both sides of
  // the switch at |y| = 1.
  for (double omega_sq : {9.81, 1e-9, 0.0, -4.0, 99.999, 100.001, -100.001, 900.0, -900.0}) {
    const double q = 0.3;
    const auto d = SwingKalmanFilter::Discretize(omega_sq, h, q);
    const auto ref = VanLoan(omega_sq, h, q);
    const double scale = 1.0 + std::abs(omega_sq) * h;
    EXPECT_LT((d.phi - ref.phi).norm(), 1e-13 * scale * ref.phi.norm()) << omega_sq;
    EXPECT_LT((d.gamma - ref.gamma).norm(), 1e-12 * ref.gamma.norm()) << omega_sq;
    EXPECT_LT((d.q - ref.q).norm(), 1e-11 * ref.q.norm()) << omega_sq;
    EXPECT_EQ(d.q(0, 1), d.q(1, 0));
    EXPECT_GT(d.q.determinant(), 0.0);
  }
  // ω = 0: the double integrator, exactly Φ = [[1, h], [0, 1]], Γ = [h²/2, h],
  // Q = q [[h³/3, h²/2], [h²/2, h]].
  const auto d = SwingKalmanFilter::Discretize(0.0, h, 2.0);
  EXPECT_DOUBLE_EQ(d.phi(0, 1), h);
  EXPECT_DOUBLE_EQ(d.gamma[0], h * h / 2);
  EXPECT_DOUBLE_EQ(d.q(0, 0), 2.0 * h * h * h / 3);
  EXPECT_DOUBLE_EQ(d.q(0, 1), 2.0 * h * h / 2);
  EXPECT_DOUBLE_EQ(d.q(1, 1), 2.0 * h);
}

// α̈ and β̈ of the full plant from its n̈ (docs/model.md §5: n̈ = −|ṅ|² p1
// + (−cβ α̈ + 2 sβ α̇ β̇) p2 − (β̈ + sβ cβ α̇²) p3) against the filter's linear model.
TEST(SwingKalmanFilterTest, LinearisedPendulumMatchesThePlantToThirdOrder) {
  const SlungLoadParameters vehicle;
  const double g = vehicle.gravity, length = vehicle.cable_length;
  const double hover = (vehicle.quadrotor_mass + vehicle.payload_mass) * g;
  auto model_error = [&](double eps) {
    // Swing, rates and tilt all O(ε); thrust 30 % above hover, so a_z = O(1).
    const Vector4d swing(0.7 * eps, -0.5 * eps, 0.3 * eps, -0.2 * eps);
    const Vector4d q = QuaternionExp(Vector3d(0.4 * eps, 0.9 * eps, 0.2));
    const auto x = SlungLoadDynamics::MakeState(Vector3d::Zero(), Vector3d(1, 0, 0), swing, q);
    SlungLoadInput u;
    u.thrust = 1.3 * hover;
    SlungLoadEvaluation r;
    SlungLoadDynamics(vehicle).Evaluate(x, u, &r);
    const Vector3d a = r.quadrotor_acceleration;
    EXPECT_GT(a.z(), 1.0);
    const double sa = std::sin(swing[0]), ca = std::cos(swing[0]);
    const double sb = std::sin(swing[1]), cb = std::cos(swing[1]);
    const Vector3d p2(0.0, ca, -sa), p3(-cb, -sb * sa, -sb * ca);
    const Vector3d n_ddot = r.derivative.segment<3>(S::kCableRate);
    const double beta_ddot = -p3.dot(n_ddot) - sb * cb * swing[2] * swing[2];
    const double alpha_ddot = (2.0 * sb * swing[2] * swing[3] - p2.dot(n_ddot)) / cb;
    const double omega_sq = (g + a.z()) / length;
    const double alpha_lin = -omega_sq * swing[0] + a.y() / length;
    const double beta_lin = -omega_sq * swing[1] - a.x() / length;
    // The terms themselves are O(ε); check they are not trivially small.
    EXPECT_GT(std::abs(a.y() / length), 0.1 * eps);
    return std::hypot(alpha_ddot - alpha_lin, beta_ddot - beta_lin);
  };
  const double e1 = model_error(0.02), e2 = model_error(0.01);
  // The model's terms are O(10 ε) rad/s²; the neglected ones are O(ε³) (the expansion of
  // (I − n nᵀ)(a + g e3) has no even-order terms), so halving ε divides the error by ≈ 8.
  EXPECT_LT(e1, 100.0 * 0.02 * 0.02 * 0.02);
  EXPECT_GT(e1 / e2, 7.0);
  EXPECT_LT(e1 / e2, 9.0);
}

// Chi-square quantile by the Wilson–Hilferty approximation (relative error < 1e-3 for ν ≥ 100).
double ChiSquareQuantile(double nu, double z) {
  const double c = 2.0 / (9.0 * nu);
  return nu * std::pow(1.0 - c + z * std::sqrt(c), 3);
}

VectorXd MeasuredState(double alpha, double beta) {
  return SlungLoadDynamics::MakeState(Vector3d::Zero(), Vector3d::Zero(),
                                      SlungLoadDynamics::SwingVector(alpha, beta, 0.0, 0.0));
}

struct NeesResult {
  double final_sum = 0.0;            // Σ over runs of the NEES (both axes) at the last step
  std::vector<double> run_averages;  // per run, the time-averaged NEES (both axes)
};

// Monte Carlo over `runs` independent runs of `steps` steps: the truth follows the filter's own
// model, discretised independently (VanLoan) with process noise of density q, measured with
// noise `true_angle_std`; the filter is told `parameters`.
NeesResult RunOnOwnModel(const SwingKalmanFilterParameters& parameters, double true_angle_std,
                         int runs, int steps) {
  const double h = parameters.sample_period, length = parameters.cable_length;
  const double q = parameters.process_noise;
  NeesResult result;
  const Vector2d x0_std(parameters.initial_angle_std, parameters.initial_rate_std);
  for (int run = 0; run < runs; ++run) {
    const uint64_t seed = 1000 + run;
    int channel = 0;
    auto normal = [&](uint64_t k) { return CounterNormal(seed, 200 + channel++ % 8, k); };
    // Truth starts at N(x̂0, P0) with x̂0 = 0 (the filter's default initial state).
    Vector2d x[2];
    for (int axis = 0; axis < 2; ++axis) {
      x[axis] = Vector2d(x0_std[0] * normal(0), x0_std[1] * normal(0));
    }
    const SwingKalmanFilter filter(parameters);
    auto context = filter.CreateDefaultContext();
    VectorXd next(filter.num_discrete_states());
    double sum = 0.0;
    for (int k = 0; k < steps; ++k) {
      const double t = k * h;
      // Time-varying acceleration: ω² changes and both inputs are exercised.
      const Vector3d a(0.8 * std::sin(0.7 * t), -0.6 * std::cos(1.1 * t), 3.0 * std::sin(0.5 * t));
      channel = 2;
      const double z_alpha = x[0][0] + true_angle_std * normal(k + 1);
      const double z_beta = x[1][0] + true_angle_std * normal(k + 1);
      filter.measured_state_input().FixValue(context.get(), MeasuredState(z_alpha, z_beta));
      filter.acceleration_input().FixValue(context.get(), a);
      filter.CalcDiscreteUpdate(*context, 0, &next);
      context->get_mutable_discrete_state() = next;
      const auto truth_model = VanLoan((parameters.gravity + a.z()) / length, h, q);
      const Eigen::LLT<Matrix2d> chol(truth_model.q);
      const double b[2] = {a.y() / length, -a.x() / length};
      const VectorXd& estimate = filter.swing_output().Eval(*context);
      double nees = 0.0;
      for (int axis = 0; axis < 2; ++axis) {
        const Vector2d w(normal(k + 1), normal(k + 1));
        x[axis] = truth_model.phi * x[axis] + truth_model.gamma * b[axis] + chol.matrixL() * w;
        const Vector2d e = x[axis] - Vector2d(estimate[axis], estimate[2 + axis]);
        nees += e.dot(filter.Covariance(*context, axis).ldlt().solve(e));
      }
      sum += nees;
      if (k == steps - 1) result.final_sum += nees;
    }
    result.run_averages.push_back(sum / steps);
  }
  return result;
}

SwingKalmanFilterParameters OwnModelParameters() {
  SwingKalmanFilterParameters p;
  p.sample_period = 0.02;
  p.angle_std = 0.01;
  p.process_noise = 0.05;
  p.initial_angle_std = 0.05;
  p.initial_rate_std = 0.2;
  return p;
}

TEST(SwingKalmanFilterTest, NeesOnItsOwnModelIsInsideTheChiSquareInterval) {
  const SwingKalmanFilterParameters p = OwnModelParameters();
  const int runs = 200, steps = 150;
  const NeesResult r = RunOnOwnModel(p, p.angle_std, runs, steps);
  // Runs are independent, so the final-step NEES summed over runs (2 axes × 2 states) is
  // χ²(4 runs) for a consistent filter; two-sided 99.9 % interval (z = 3.29).
  const double nu = 4.0 * runs;
  EXPECT_GT(r.final_sum, ChiSquareQuantile(nu, -3.29));
  EXPECT_LT(r.final_sum, ChiSquareQuantile(nu, 3.29));
  // The time-averaged NEES of one run has mean 4 whatever its (unknown) time correlation; the
  // run averages are iid, so their mean is within 4 standard errors of 4.
  double mean = 0.0, var = 0.0;
  for (double v : r.run_averages) mean += v / runs;
  for (double v : r.run_averages) var += (v - mean) * (v - mean) / (runs - 1);
  EXPECT_NEAR(mean, 4.0, 4.0 * std::sqrt(var / runs));
  std::printf("final-step NEES sum %.1f in [%.1f, %.1f]; time-averaged NEES %.3f +- %.3f\n",
              r.final_sum, ChiSquareQuantile(nu, -3.29), ChiSquareQuantile(nu, 3.29), mean,
              std::sqrt(var / runs));
}

TEST(SwingKalmanFilterTest, NeesDetectsAFilterThatUnderstatesTheMeasurementNoise) {
  // The same runs with the measurements 3× noisier than the filter assumes: the test above
  // must be able to fail.
  const SwingKalmanFilterParameters p = OwnModelParameters();
  const int runs = 200;
  const NeesResult r = RunOnOwnModel(p, 3.0 * p.angle_std, runs, 150);
  EXPECT_GT(r.final_sum, ChiSquareQuantile(4.0 * runs, 3.29));
  std::printf("understated noise: final-step NEES sum %.1f\n", r.final_sum);
}

// Sinusoidal forces on the quadrotor and a modulated thrust: a known, time-varying p̈_q.
class Excitation final : public LeafSystem {
 public:
  explicit Excitation(double hover) : LeafSystem("excitation"), hover_(hover) {
    DeclareVectorOutputPort("thrust", 1, &Excitation::CalcThrust, DirectFeedthrough::kNo);
    DeclareVectorOutputPort("force", 3, &Excitation::CalcForce, DirectFeedthrough::kNo);
  }

 private:
  void CalcThrust(const Context& c, VectorXd* y) const {
    (*y)[0] = hover_ * (1.0 + 0.1 * std::sin(0.7 * c.get_time()));
  }
  void CalcForce(const Context& c, VectorXd* y) const {
    const double t = c.get_time();
    *y = Vector3d(0.4 * std::sin(1.3 * t), 0.3 * std::cos(0.9 * t), 0.0);
  }
  double hover_;
};

TEST(SwingKalmanFilterTest, OnTheNonlinearPlantTheErrorIsWithinThreeSigmaAndRatesBeatDifferencing) {
  const double h = 0.01, horizon = 20.0, sigma = 0.01;
  const SlungLoadParameters vehicle;
  DiagramBuilder builder;
  const VectorXd x0 = QuadrotorSlungLoadPlant::MakeState(Vector3d::Zero(), 0.04, -0.03, 0.0, 0.1);
  auto* plant = builder.AddSystem<QuadrotorSlungLoadPlant>(vehicle, x0);
  auto* excitation = builder.AddSystem<Excitation>((vehicle.quadrotor_mass + vehicle.payload_mass) *
                                                   vehicle.gravity);
  auto* zero3 = builder.AddSystem<ConstantVectorSource>(Vector3d::Zero(), "zero");
  StateSensorParameters sensing;
  sensing.sample_period = h;
  sensing.swing_angle_std = sigma;
  sensing.seed = 11;
  auto* sensor = builder.AddSystem<StateSensor>(sensing, x0);
  SwingKalmanFilterParameters estimation;
  estimation.sample_period = h;
  estimation.angle_std = sigma;
  estimation.process_noise = 1e-5;
  // Initial estimate: hanging still, straight down (the truth is 0.04, −0.03 rad, 0.1 rad/s).
  auto* filter = builder.AddSystem<SwingKalmanFilter>(estimation);
  auto* truth_log = builder.AddSystem<VectorLogSink>(4, h, std::vector<std::string>{}, "truth");
  auto* swing_log = builder.AddSystem<VectorLogSink>(4, h, std::vector<std::string>{}, "swing");
  auto* std_log = builder.AddSystem<VectorLogSink>(4, h, std::vector<std::string>{}, "std");
  auto* measured_log =
      builder.AddSystem<VectorLogSink>(S::kSize, h, std::vector<std::string>{}, "measured");
  auto* state_log = builder.AddSystem<VectorLogSink>(S::kSize, h, std::vector<std::string>{}, "st");
  builder.Connect(excitation->GetOutputPort("thrust"), plant->thrust_input());
  builder.Connect(zero3->get_output_port(), plant->torque_input());
  builder.Connect(excitation->GetOutputPort("force"), plant->force_quadrotor_input());
  builder.Connect(zero3->get_output_port(), plant->force_payload_input());
  builder.Connect(plant->state_output(), sensor->state_input());
  builder.Connect(sensor->measured_state_output(), filter->measured_state_input());
  builder.Connect(plant->acceleration_output(), filter->acceleration_input());
  builder.Connect(plant->swing_output(), truth_log->get_input_port());
  builder.Connect(filter->swing_output(), swing_log->get_input_port());
  builder.Connect(filter->swing_std_output(), std_log->get_input_port());
  builder.Connect(sensor->measured_state_output(), measured_log->get_input_port());
  builder.Connect(filter->state_output(), state_log->get_input_port());
  auto diagram = builder.Build();
  Simulator sim(*diagram);
  sim.AdvanceTo(horizon);
  const Context& c = sim.get_context();
  const TimeSeries& truth = truth_log->FindLog(c);
  const TimeSeries& swing = swing_log->FindLog(c);
  const TimeSeries& std_dev = std_log->FindLog(c);
  const TimeSeries& measured = measured_log->FindLog(c);
  const TimeSeries& state = state_log->FindLog(c);
  const int n = truth.size();
  ASSERT_EQ(n, static_cast<int>(std::lround(horizon / h)) + 1);

  const int settled = static_cast<int>(std::lround(2.0 / h));
  int inside[4] = {0, 0, 0, 0};
  double filter_sq = 0.0, difference_sq = 0.0, predicted_sq = 0.0, peak = 0.0;
  Eigen::MatrixXd z(2, n);
  for (int k = 0; k < n; ++k) {
    const VectorXd m = measured.row(k);
    z.col(k) = SlungLoadDynamics::SwingFromCable(m.segment<3>(S::kCableDirection),
                                                 m.segment<3>(S::kCableRate))
                   .head<2>();
  }
  for (int k = 0; k < n; ++k) {
    const VectorXd x = truth.row(k), e = swing.row(k) - x, s = std_dev.row(k);
    peak = std::max(peak, x.head<2>().cwiseAbs().maxCoeff());
    for (int i = 0; i < 4; ++i) inside[i] += std::abs(e[i]) <= 3.0 * s[i];
    if (k == 0) continue;
    // Rate statistics after the initial transient (P0 decays within ≈ 1 s).
    if (k >= settled) {
      filter_sq += e.tail<2>().squaredNorm();
      predicted_sq += s.tail<2>().squaredNorm();
    }
    // The difference quotient of the samples at t_{k−1}, t_k is compared with the truth's mean
    // rate over that interval, its most favourable reference.
    const Vector2d difference = (z.col(k) - z.col(k - 1)) / h;
    const Vector2d mean_rate = 0.5 * (x.tail<2>() + truth.row(k - 1).tail<2>());
    if (k >= settled) difference_sq += (difference - mean_rate).squaredNorm();
    // "state" is the sample of t_{k−1} with the cable rebuilt from the estimate for t_k.
    const VectorXd st = state.row(k);
    ASSERT_NEAR(st.segment<3>(S::kCableDirection).norm(), 1.0, 1e-15);
    ASSERT_NEAR(st.segment<3>(S::kCableDirection).dot(st.segment<3>(S::kCableRate)), 0.0, 1e-15);
    ASSERT_TRUE((st.head<6>().array() == measured.row(k - 1).head<6>().array()).all());
  }
  EXPECT_GT(peak, 0.03);  // the swing is excited well beyond the noise
  for (int i = 0; i < 4; ++i) EXPECT_GE(inside[i], 0.99 * n) << "channel " << i;
  const double rms_filter = std::sqrt(filter_sq / (n - settled));
  const double rms_difference = std::sqrt(difference_sq / (n - settled));
  // Differencing has noise √2 σ / h = 1.4 rad/s per axis; the filter's rate error must be far
  // below that and consistent with the rate std it reports.
  EXPECT_LT(rms_filter, 0.2 * rms_difference);
  EXPECT_LT(rms_filter, 1.5 * std::sqrt(predicted_sq / (n - settled)));
  RecordProperty("rate_rms_filter", std::to_string(rms_filter));
  RecordProperty("rate_rms_difference", std::to_string(rms_difference));
  std::printf(
      "rate rms: filter %.4f, differencing %.4f, predicted %.4f rad/s; inside 3σ: %d %d %d %d of "
      "%d\n",
      rms_filter, rms_difference, std::sqrt(predicted_sq / (n - settled)), inside[0], inside[1],
      inside[2], inside[3], n);
}

TEST(SwingKalmanFilterTest, NoOutputIsFeedthroughSoTheAccelerationClosesNoLoop) {
  const SwingKalmanFilter filter{SwingKalmanFilterParameters{}};
  for (int i = 0; i < filter.num_output_ports(); ++i) {
    EXPECT_FALSE(filter.get_output_port(i).direct_feedthrough());
  }
  // plant.acceleration (feedthrough of thrust) → filter → a feedthrough thrust law → plant.
  DiagramBuilder builder;
  auto* plant = builder.AddSystem<QuadrotorSlungLoadPlant>();
  auto* f = builder.AddSystem<SwingKalmanFilter>(SwingKalmanFilterParameters{});
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(1, S::kSize);
  k(0, S::kVelocity + 2) = -1.0;
  auto* law = builder.AddSystem<Gain>(k, "law");
  auto* zero3 = builder.AddSystem<ConstantVectorSource>(Vector3d::Zero(), "zero");
  builder.Connect(plant->state_output(), f->measured_state_input());
  builder.Connect(plant->acceleration_output(), f->acceleration_input());
  builder.Connect(f->state_output(), law->get_input_port());
  builder.Connect(law->get_output_port(), plant->thrust_input());
  builder.Connect(zero3->get_output_port(), plant->torque_input());
  builder.Connect(zero3->get_output_port(), plant->force_quadrotor_input());
  builder.Connect(zero3->get_output_port(), plant->force_payload_input());
  EXPECT_NO_THROW(builder.Build());
}

TEST(SwingKalmanFilterTest, OutputsBeforeTheFirstUpdateAreTheInitialStateAndCovariance) {
  SwingKalmanFilterParameters p;
  p.initial_angle_std = 0.07;
  p.initial_rate_std = 0.3;
  const VectorXd x0 = QuadrotorSlungLoadPlant::MakeState(Vector3d(1, 2, 3), 0.1, -0.2, 0.3, 0.4);
  const SwingKalmanFilter filter(p, x0);
  auto context = filter.CreateDefaultContext();
  EXPECT_TRUE((filter.state_output().Eval(*context).array() == x0.array()).all());
  EXPECT_LT((filter.swing_output().Eval(*context) - Vector4d(0.1, -0.2, 0.3, 0.4)).norm(), 1e-14);
  EXPECT_LT((filter.swing_std_output().Eval(*context) - Vector4d(0.07, 0.07, 0.3, 0.3)).norm(),
            1e-15);
}

TEST(SwingKalmanFilterTest, UpdateDoesNotAllocate) {
  if (!test::kAllocationCounting) GTEST_SKIP() << "allocation counting disabled (sanitizer)";
  const SwingKalmanFilter filter{SwingKalmanFilterParameters{}};
  auto context = filter.CreateDefaultContext();
  filter.measured_state_input().FixValue(context.get(), MeasuredState(0.01, -0.02));
  filter.acceleration_input().FixValue(context.get(), Vector3d(0.1, 0.2, 0.3));
  VectorXd next(filter.num_discrete_states());
  filter.CalcDiscreteUpdate(*context, 0, &next);
  const long before = test::AllocationCount();
  for (int k = 0; k < 100; ++k) {
    filter.CalcDiscreteUpdate(*context, 0, &next);
    context->get_mutable_discrete_state() = next;
    filter.state_output().Eval(*context);
    filter.swing_std_output().Eval(*context);
  }
  EXPECT_EQ(test::AllocationCount() - before, 0);
}

TEST(SwingKalmanFilterTest, RejectsInvalidParameters) {
  SwingKalmanFilterParameters p;
  p.angle_std = 0.0;
  try {
    SwingKalmanFilter filter(p);
    FAIL() << "angle_std = 0 must be rejected";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("angle_std"), std::string::npos) << e.what();
  }
  p = {};
  p.process_noise = -1.0;
  EXPECT_THROW(SwingKalmanFilter{p}, std::invalid_argument);
  p = {};
  p.sample_period = std::nan("");
  EXPECT_THROW(SwingKalmanFilter{p}, std::invalid_argument);
  EXPECT_THROW(SwingKalmanFilter(SwingKalmanFilterParameters{}, VectorXd::Zero(19)),
               std::invalid_argument);
}

}  // namespace
}  // namespace slung
