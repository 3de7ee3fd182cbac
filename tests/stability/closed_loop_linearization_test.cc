// The test that ties the linear analysis (design/closed_loop_matrix, A2 of eq. 70) to the
// simulated system: the full nonlinear closed loop of a scenario (plant, var-param position
// controller, geometric attitude controller, mass estimator), linearised numerically at hover,
// has position–swing modes equal to the eigenvalues of A2 up to the finite bandwidth of the
// attitude loop. Prints the tables quoted in docs/stability.md ("Linearisation").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "closed_loop/closed_loop.h"
#include "config/scenario.h"
#include "stability/augmented_closed_loop.h"
#include "stability/closed_loop_matrix.h"
#include "stability/disturbance_closed_loop.h"
#include "stability/full_loop_matrix.h"
#include "stability/linearization.h"
#include "stability/lyapunov.h"
#include "systems/controllers/geometric_attitude_controller.h"
#include "systems/controllers/paper_gain_schedule.h"
#include "systems/plant/slung_load_state.h"
#include "tests/stability/design_test_util.h"

namespace slung {
namespace {

// Local coordinates of the closed loop at hover: the 10 of A2 (eq. 70), then the attitude
// (rotation vector δθ, R = R_d Exp(δθ)) and body rates, then (optionally) m̂ − m_p.
constexpr int kNumSlow = ClosedLoopState::kSize;  // e_p, ė_p, (α, β), (α̇, β̇)
constexpr int kAttitude = 10;
constexpr int kRates = 13;
constexpr int kNumLocal = 16;

// The paper's p_d (Sec. IV-A) as the hover point.
const Eigen::Vector3d kHoverPoint(1.0, 1.0, 1.0);

Scenario HoverScenario(double payload_mass, double attitude_frequency) {
  Scenario s;
  s.name = "hover";
  s.vehicle.payload_mass = payload_mass;
  s.gain_schedule = std::make_shared<PaperGainSchedule>();
  s.initial_mass_estimate = payload_mass;
  s.drag_enabled = false;  // drag vanishes at rest anyway; off so nothing else enters
  s.trajectory.type = TrajectorySpec::Type::kSetPoint;
  s.trajectory.set_point = kHoverPoint;
  s.initial_position = kHoverPoint;
  s.attitude_natural_frequency = attitude_frequency;
  return s;
}

struct HoverModel {
  Eigen::MatrixXd a;                 // in the local coordinates (16, or 17 with m̂ free)
  double invariance_residual = 0.0;  // of the chart (ExpressInCoordinates)
  double max_abs_xdot0 = 0.0;        // |f| at the operating point
  int num_states = 0;                // of the whole diagram
};

// Linearises BuildClosedLoop(scenario) at its initial state. With `estimator_free` the mass
// estimate is a coordinate (after the 16 local ones); otherwise it is held at its initial
// value. With `disturbance_free` (disturbance_adaptive only) δ̂ follows it (3 coordinates).
HoverModel LinearizeHover(const Scenario& scenario, bool estimator_free,
                          bool disturbance_free = false) {
  const ClosedLoop loop = BuildClosedLoop(scenario, /*log=*/false);
  const Diagram& d = *loop.diagram;
  auto context = d.CreateDefaultContext();
  const int plant = d.continuous_state_offset(d.GetSubsystemIndex(*loop.plant));
  const int estimator = d.continuous_state_offset(d.GetSubsystemIndex(*loop.mass_estimator));
  const int disturbance =
      disturbance_free ? d.continuous_state_offset(d.GetSubsystemIndex(*loop.disturbance_estimator))
                       : -10;
  HoverModel out;
  out.num_states = d.num_continuous_states();

  LinearizationOptions options;
  options.inputs = false;  // the closed loop has no exported inputs
  std::vector<int> held;
  for (int i = 0; i < out.num_states; ++i) {
    const bool is_plant = i >= plant && i < plant + SlungLoadState::kSize;
    const bool is_disturbance = i >= disturbance && i < disturbance + 3;
    if (!is_plant && !(estimator_free && i == estimator) && !is_disturbance) held.push_back(i);
  }
  options.state_indices = StateIndicesExcept(out.num_states, held);
  const LinearModel full = Linearize(d, *context, options);
  out.max_abs_xdot0 = full.xdot0.cwiseAbs().maxCoeff();

  // Row of `state_indices` holding diagram state i.
  auto row = [&](int i) {
    return static_cast<int>(std::find(full.state_indices.begin(), full.state_indices.end(), i) -
                            full.state_indices.begin());
  };
  const int nz = kNumLocal + (estimator_free ? 1 : 0) + (disturbance_free ? 3 : 0);
  // ∂x/∂z at hover (γ = 0, γ̇ = 0, R = I): n = [sβ, −cβ sα, −cβ cα] gives ∂n/∂α = −e_y,
  // ∂n/∂β = e_x and ṅ = (∂n/∂γ) γ̇; q = (cos(|δθ|/2), sin(|δθ|/2) δθ/|δθ|) gives ∂q_xyz/∂δθ = I/2.
  Eigen::MatrixXd phi = Eigen::MatrixXd::Zero(static_cast<int>(full.state_indices.size()), nz);
  using S = SlungLoadState;
  using Q = ClosedLoopState;
  for (int k = 0; k < 3; ++k) {
    phi(row(plant + S::kPosition + k), Q::kPositionError + k) = 1.0;
    phi(row(plant + S::kVelocity + k), Q::kVelocityError + k) = 1.0;
    phi(row(plant + S::kQuaternion + 1 + k), kAttitude + k) = 0.5;
    phi(row(plant + S::kAngularVelocity + k), kRates + k) = 1.0;
  }
  phi(row(plant + S::kCableDirection + 1), Q::kSwingAngle + 0) = -1.0;  // α
  phi(row(plant + S::kCableDirection + 0), Q::kSwingAngle + 1) = 1.0;   // β
  phi(row(plant + S::kCableRate + 1), Q::kSwingRate + 0) = -1.0;        // α̇
  phi(row(plant + S::kCableRate + 0), Q::kSwingRate + 1) = 1.0;         // β̇
  if (estimator_free) phi(row(estimator), kNumLocal) = 1.0;
  if (disturbance_free) {
    for (int k = 0; k < 3; ++k) phi(row(disturbance + k), nz - 3 + k) = 1.0;
  }
  const LinearModel local = ExpressInCoordinates(full, phi, &out.invariance_residual);
  out.a = local.a;
  return out;
}

// Indices of the `count` eigenvalues of smallest modulus, and the ratio between the next
// modulus and the largest selected one (the spectral gap that makes the selection unambiguous).
std::vector<int> SlowestModes(const Eigen::VectorXcd& ev, int count, double* gap) {
  std::vector<int> order(ev.size());
  for (int i = 0; i < ev.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](int i, int j) { return std::abs(ev(i)) < std::abs(ev(j)); });
  *gap = std::abs(ev(order[count])) / std::abs(ev(order[count - 1]));
  order.resize(count);
  return order;
}

struct SlowSubsystem {
  Eigen::VectorXcd eigenvalues;  // the kNumSlow slowest of the linearisation
  Eigen::MatrixXd matrix;        // the flow on their invariant subspace, in (e_p, ė_p, γ, γ̇)
  double gap = 0.0;
  double imaginary_residue = 0.0;
};

// The slow invariant subspace V (eigenvectors of the kNumSlow slowest modes) is a graph over
// the first kNumSlow coordinates; in those coordinates the flow on it is T Λ T⁻¹, T = V's top
// rows. As the attitude loop gets faster this tends to A2 itself (not just its spectrum), which
// fixes the signs of the coupling blocks (the printed (71) is only similar to A2).
SlowSubsystem SlowPart(const Eigen::MatrixXd& a) {
  const Eigen::ComplexEigenSolver<Eigen::MatrixXcd> solver(a.cast<std::complex<double>>());
  SlowSubsystem out;
  const std::vector<int> slow = SlowestModes(solver.eigenvalues(), kNumSlow, &out.gap);
  Eigen::MatrixXcd t(kNumSlow, kNumSlow);
  out.eigenvalues.resize(kNumSlow);
  for (int k = 0; k < kNumSlow; ++k) {
    out.eigenvalues(k) = solver.eigenvalues()(slow[k]);
    t.col(k) = solver.eigenvectors().col(slow[k]).head(kNumSlow);
  }
  const Eigen::MatrixXcd m = t * out.eigenvalues.asDiagonal() * t.inverse();
  out.matrix = m.real();
  out.imaginary_residue = m.imag().cwiseAbs().maxCoeff();
  return out;
}

Eigen::VectorXcd A2Eigenvalues(double payload_mass, const Scenario& s) {
  return ClosedLoopMatrix(PaperGainSchedule().Evaluate(payload_mass), s.vehicle.cable_length,
                          s.vehicle.gravity)
      .eigenvalues();
}

// The hover closed loop with the attitude loop kept, derived by hand in the local coordinates
// z = (q2, δθ, Ω) (FullHoverLoopMatrix, stability/full_loop_matrix.h, here without model
// mismatch), as a second formulation of what LinearizeHover computes numerically.
// Perfect attitude gives A2; the finite-bandwidth attitude loop enters through the tilt:
//   * the controller's desired force F_d = (m_q I + m_p n nᵀ)(g e3 + u_q + L E u_L) (eq. 50–51
//     at hover, m̂ = m_p) has the horizontal part F_dh = m_q a_h − m_p g n_h, with a = u_q +
//     L E u_L the commanded acceleration (the rows ë_p of A2) and n_h = (β, −α) (eq. 2);
//   * R_d e3 = F_d/f with f = (m_q + m_p) g gives the desired tilt δθ_d = (−F_dy, F_dx, 0)/f;
//   * the thrust acts along R e3 = e3 + δθ × e3, i.e. F_h = f (δθ_y, −δθ_x); the horizontal
//     response to the force error is g_q (F_h − F_dh) = (F_h − F_dh)/m_q on the quadrotor and,
//     through the pendulum γ̈ = −(g/L) γ + (1/L) Eᵀ p̈_q, (1/L) Eᵀ of that on the swing;
//   * J δθ̈ = K_R (δθ_d − δθ) − K_Ω δθ̇ (eq. 24 with Ω_d = 0, e_R ≈ δθ_d − δθ).
// The vertical channel is A2's: tilt enters ë_z only at second order.
Eigen::MatrixXd HandDerivedHoverMatrix(const Scenario& s) {
  FullLoopParameters p;
  p.quadrotor_mass = p.assumed_quadrotor_mass = s.vehicle.quadrotor_mass;
  p.payload_mass = s.vehicle.payload_mass;
  p.cable_length = p.assumed_cable_length = s.vehicle.cable_length;
  p.gravity = s.vehicle.gravity;
  p.inertia_diagonal = s.vehicle.inertia_diagonal;
  p.attitude_frequency = s.attitude_natural_frequency;
  p.attitude_damping = s.attitude_damping_ratio;
  return FullHoverLoopMatrix(s.gain_schedule->Evaluate(p.payload_mass), p);
}

TEST(ClosedLoopLinearizationTest, HoverIsAnExactEquilibriumAndTheChartIsInvariant) {
  for (double mp : {0.5, 1.0}) {
    const HoverModel h = LinearizeHover(HoverScenario(mp, 30.0), false);
    // Plant (19) + mass estimator (1); the set-point trajectory has no state.
    EXPECT_EQ(h.num_states, SlungLoadState::kSize + 1);
    // f(x*) = 0 up to round-off of the thrust against gravity ((m_q + m_p) g ≈ 15 N).
    EXPECT_LT(h.max_abs_xdot0, 1e-12) << mp;
    // The motion stays on |n| = 1, n·ṅ = 0, |q| = 1: the 16 local coordinates are exact.
    EXPECT_LT(h.invariance_residual, 1e-8) << mp;
  }
}

TEST(ClosedLoopLinearizationTest, LinearizationEqualsTheHandDerivedModelWithAttitudeLoop) {
  // Exact agreement (up to finite-difference error) at every attitude bandwidth: the numerical
  // linearisation of the diagram and the derivation above are two formulations of one model.
  for (double mp : {0.5, 1.0}) {
    for (double w : {30.0, 100.0, 300.0, 1000.0}) {
      const Scenario s = HoverScenario(mp, w);
      const HoverModel h = LinearizeHover(s, false);
      const Eigen::MatrixXd hand = HandDerivedHoverMatrix(s);
      const double scale = hand.cwiseAbs().maxCoeff();  // k_R/J ~ ω², up to 1e6
      const double diff = (h.a - hand).cwiseAbs().maxCoeff();
      std::printf("m_p = %.1f kg, w_att = %4.0f: max |A_lin - A_hand| = %.2e (max |A| = %.3g)\n",
                  mp, w, diff, scale);
      EXPECT_LT(diff, 1e-10 * scale) << mp << " " << w;
      EXPECT_LT(testing::EigenvalueSetDistance(h.a.eigenvalues(), hand.eigenvalues()),
                1e-6 * std::sqrt(scale))
          << mp << " " << w;
    }
  }
}

TEST(ClosedLoopLinearizationTest, SlowModesApproachA2AsTheAttitudeLoopGetsFaster) {
  const std::vector<double> frequencies = {30.0, 100.0, 300.0, 1000.0};
  for (double mp : {0.5, 1.0}) {
    const Scenario base = HoverScenario(mp, 30.0);
    const Eigen::VectorXcd a2_eigenvalues = A2Eigenvalues(mp, base);
    const Matrix10d a2 = ClosedLoopMatrix(PaperGainSchedule().Evaluate(mp),
                                          base.vehicle.cable_length, base.vehicle.gravity);
    const Matrix10d printed = PrintedClosedLoopMatrix(
        PaperGainSchedule().Evaluate(mp), base.vehicle.cable_length, base.vehicle.gravity);
    const double r = a2_eigenvalues.cwiseAbs().maxCoeff();
    std::printf("m_p = %.1f kg: A2 eigenvalues", mp);
    for (int i = 0; i < kNumSlow; ++i) {
      std::printf(" %.4f%+.4fi", a2_eigenvalues(i).real(), a2_eigenvalues(i).imag());
    }
    std::printf(", max Re %.4f\n%8s %11s %10s %11s %11s %11s %7s\n",
                a2_eigenvalues.real().maxCoeff(), "w_att", "eig error", "err*w_att", "|As-A2|max",
                "|As-A71|max", "max Re lin", "gap");
    std::vector<double> errors;
    for (double w : frequencies) {
      const HoverModel h = LinearizeHover(HoverScenario(mp, w), false);
      const SlowSubsystem slow = SlowPart(h.a);
      const double error = testing::EigenvalueSetDistance(slow.eigenvalues, a2_eigenvalues);
      if (w == frequencies.front()) {
        std::printf("  slow modes of the linearisation at w_att = %.0f:", w);
        for (int i = 0; i < kNumSlow; ++i) {
          std::printf(" %.4f%+.4fi", slow.eigenvalues(i).real(), slow.eigenvalues(i).imag());
        }
        std::printf("\n");
      }
      const double matrix_error = (slow.matrix - a2).cwiseAbs().maxCoeff();
      const double printed_error = (slow.matrix - printed).cwiseAbs().maxCoeff();
      std::printf("%8.0f %11.3e %10.3f %11.3e %11.3e %11.4f %7.1f\n", w, error, error * w,
                  matrix_error, printed_error, h.a.eigenvalues().real().maxCoeff(), slow.gap);
      // The 10 slowest modes are well separated from the 6 attitude modes (modulus ~ ω_att).
      EXPECT_GT(slow.gap, 3.0) << w;
      EXPECT_LT(slow.imaginary_residue, 1e-6);
      errors.push_back(error);
      // The roll/pitch loop is a lag ω²/(s² + 2ζωs + ω²) = 1 − εs + O((εs)²), ε = 2ζ/ω, on
      // the horizontal force, so a slow mode λ moves by O(ε|λ|²) ≤ ε r², r = max |λ(A2)|, once
      // ε r ≪ 1. At ω = 30, ε r = 0.36 and the expansion is not yet accurate (the hand-derived
      // model above covers that case exactly); from ω = 100 (ε r = 0.11) on, it bounds the error.
      const double eps = 2.0 * base.attitude_damping_ratio / w;
      if (eps * r > 0.15) continue;
      EXPECT_LT(error, eps * r * r) << mp << " " << w;
      EXPECT_LT(matrix_error, 2.0 * eps * r * r) << mp << " " << w;
      // Entry by entry the flow on the slow subspace is A2, not the printed (71), which
      // differs from A2 by 2 K_pq/L, 2 L K_pL, ... on the coupling blocks.
      EXPECT_LT(matrix_error, 0.25 * (a2 - printed).cwiseAbs().maxCoeff()) << mp << " " << w;
      EXPECT_GT(printed_error, 0.75 * (a2 - printed).cwiseAbs().maxCoeff()) << mp << " " << w;
    }
    // In that regime the error is first order in 1/ω: it falls by about the frequency ratio.
    for (size_t i = 2; i < errors.size(); ++i) {
      const double ratio = errors[i - 1] / errors[i];
      const double expected = frequencies[i] / frequencies[i - 1];
      EXPECT_GT(ratio, 0.8 * expected) << mp << " step " << i;
      EXPECT_LT(ratio, 1.25 * expected) << mp << " step " << i;
    }
  }
}

TEST(ClosedLoopLinearizationTest, VerticalAndYawModesAreExactAtAnyAttitudeBandwidth) {
  for (double mp : {0.5, 1.0}) {
    const HoverModel h = LinearizeHover(HoverScenario(mp, 30.0), false);
    const Eigen::VectorXcd ev = h.a.eigenvalues();
    // At hover the thrust magnitude acts at once and tilt enters ë_z only to second order, so
    // the z block λ² + k_dz λ + k_pz (eq. 70) is exact: for Table 2, (λ + 1)(λ + 6).
    const PositionGains k = PaperGainSchedule().Evaluate(mp);
    // Yaw decouples too: J_z λ² + K_Ω,z λ + k_R = 0 (GeometricAttitudeController, eq. 24).
    const Scenario s = HoverScenario(mp, 30.0);
    const AttitudeGains att = AttitudeGains::FromBandwidth(
        s.vehicle.inertia_diagonal, s.attitude_natural_frequency, s.attitude_damping_ratio);
    auto roots = [](double a, double b, double c) {
      const std::complex<double> disc = std::sqrt(std::complex<double>(b * b - 4 * a * c));
      return std::pair{(-b + disc) / (2 * a), (-b - disc) / (2 * a)};
    };
    const auto [z1, z2] = roots(1.0, k.kdq(2), k.kpq(2));
    const auto [y1, y2] = roots(s.vehicle.inertia_diagonal(2), att.komega(2), att.kr(2));
    for (const std::complex<double> target : {z1, z2, y1, y2}) {
      double nearest = 1e300;
      for (int i = 0; i < ev.size(); ++i) nearest = std::min(nearest, std::abs(ev(i) - target));
      EXPECT_LT(nearest, 1e-6 * std::max(1.0, std::abs(target))) << mp << " " << target;
    }
  }
}

TEST(ClosedLoopLinearizationTest, FreeMassEstimateMatchesTheAugmentedLoop) {
  // With m̂ a state, the linearisation is the 11×11 AugmentedClosedLoopMatrix (A2 bordered by
  // the estimator row +k_m u_qz and the thrust column g/M), again up to the attitude lag.
  for (double mp : {0.5, 1.0}) {
    const Scenario s = HoverScenario(mp, 1000.0);
    LinearModelParameters model;
    model.quadrotor_mass = s.vehicle.quadrotor_mass;
    model.cable_length = s.vehicle.cable_length;
    model.gravity = s.vehicle.gravity;
    const Matrix11d aug = AugmentedClosedLoopMatrix(PaperGainSchedule().Evaluate(mp), mp, model,
                                                    EstimatorSign::kCorrected);
    const HoverModel h = LinearizeHover(s, true);
    ASSERT_EQ(h.a.rows(), kNumLocal + 1);
    // The vertical-estimator part is exact (no tilt involved): compare the (e_z, ė_z, m̂) rows.
    const int z = ClosedLoopState::kPositionError + 2, vz = ClosedLoopState::kVelocityError + 2;
    const int m_lin = kNumLocal, m_aug = 10;
    const int lin_idx[3] = {z, vz, m_lin};
    const int aug_idx[3] = {z, vz, m_aug};
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        EXPECT_NEAR(h.a(lin_idx[i], lin_idx[j]), aug(aug_idx[i], aug_idx[j]), 1e-6)
            << mp << " " << i << " " << j;
      }
    }
    // All 11 slow eigenvalues.
    const Eigen::ComplexEigenSolver<Eigen::MatrixXcd> solver(h.a.cast<std::complex<double>>());
    double gap = 0;
    const std::vector<int> slow = SlowestModes(solver.eigenvalues(), 11, &gap);
    Eigen::VectorXcd lin(11);
    for (int k = 0; k < 11; ++k) lin(k) = solver.eigenvalues()(slow[k]);
    const Eigen::VectorXcd expected = aug.eigenvalues();
    // The same first-order bound as for A2 (the estimator adds a slow vertical mode only).
    const double lag = 2.0 * s.attitude_damping_ratio / s.attitude_natural_frequency;
    const double r = A2Eigenvalues(mp, s).cwiseAbs().maxCoeff();
    EXPECT_LT(testing::EigenvalueSetDistance(lin, expected), lag * r * r) << mp;
    // The printed sign −k_m u_qz would put a real eigenvalue in the right half plane; the
    // simulated estimator has none.
    EXPECT_LT(lin.real().maxCoeff(), 0.0) << mp;
  }
}

TEST(ClosedLoopLinearizationTest, DisturbanceAdaptiveLoopMatchesTheAugmentedMatrix) {
  // With m̂ and δ̂ free, the linearisation of the disturbance-adaptive diagram is the 14×14
  // DisturbanceAdaptiveClosedLoopMatrix up to the attitude lag; the rows of the estimators and
  // the entries through which δ̂ acts do not involve the tilt and are compared exactly.
  for (double mp : {0.5, 1.0}) {
    Scenario s = HoverScenario(mp, 1000.0);
    s.controller = ControllerType::kDisturbanceAdaptive;
    s.disturbance_estimator.rate = Eigen::Vector3d(1.0, 0.7, 1.5);
    s.disturbance_estimator.leakage = Eigen::Vector3d(0.0, 0.2, 0.8);
    LinearModelParameters model;
    model.quadrotor_mass = s.vehicle.quadrotor_mass;
    model.cable_length = s.vehicle.cable_length;
    model.gravity = s.vehicle.gravity;
    const Matrix14d aug = DisturbanceAdaptiveClosedLoopMatrix(PaperGainSchedule().Evaluate(mp), mp,
                                                              model, s.disturbance_estimator);
    const HoverModel h = LinearizeHover(s, true, true);
    ASSERT_EQ(h.a.rows(), kNumLocal + 4);
    EXPECT_LT(h.max_abs_xdot0, 1e-9);
    // Map of the 14 coordinates of `aug` into the linearisation's.
    int map[14];
    for (int i = 0; i < 10; ++i) map[i] = i;
    for (int i = 10; i < 14; ++i) map[i] = kNumLocal + (i - 10);
    const int z = ClosedLoopState::kPositionError + 2, vz = ClosedLoopState::kVelocityError + 2;
    for (int i : {z, vz, 10, 11, 12, 13}) {
      for (int j : {0, 1, 2, 3, 4, 5, 10, 11, 12, 13}) {
        EXPECT_NEAR(h.a(map[i], map[j]), aug(i, j), 1e-6) << mp << " " << i << " " << j;
      }
    }
    // All 14 slow eigenvalues, to the first-order attitude-lag bound used for A2.
    const Eigen::ComplexEigenSolver<Eigen::MatrixXcd> solver(h.a.cast<std::complex<double>>());
    double gap = 0;
    const std::vector<int> slow = SlowestModes(solver.eigenvalues(), 14, &gap);
    Eigen::VectorXcd lin(14);
    for (int k = 0; k < 14; ++k) lin(k) = solver.eigenvalues()(slow[k]);
    const double lag = 2.0 * s.attitude_damping_ratio / s.attitude_natural_frequency;
    const double r = A2Eigenvalues(mp, s).cwiseAbs().maxCoeff();
    EXPECT_LT(testing::EigenvalueSetDistance(lin, aug.eigenvalues()), lag * r * r) << mp;
    // The closed forms of the blocks' characteristic polynomials have the matrix's roots, and
    // their Hurwitz conditions agree with the eigenvalues.
    const Eigen::VectorXcd ev = aug.eigenvalues();
    for (const auto& [p, count] :
         {std::pair{HorizontalDisturbanceCharacteristicPolynomial(
                        XBetaGains(PaperGainSchedule().Evaluate(mp)), 1.0, 9.81,
                        s.disturbance_estimator.rate.x(), s.disturbance_estimator.leakage.x()),
                    5},
          std::pair{VerticalDisturbanceCharacteristicPolynomial(
                        PaperGainSchedule().Evaluate(mp), mp, model,
                        s.disturbance_estimator.rate.z(), s.disturbance_estimator.leakage.z()),
                    4}}) {
      int roots = 0;
      for (int k = 0; k < 14; ++k) {
        std::complex<double> value = 0.0;
        for (int c = 0; c < p.size(); ++c) value = value * ev(k) + p(c);
        if (std::abs(value) < 1e-8 * (1.0 + std::pow(std::abs(ev(k)), p.size() - 1))) ++roots;
      }
      EXPECT_GE(roots, count) << mp;
    }
    const bool hurwitz = aug.eigenvalues().real().maxCoeff() < 0.0;
    EXPECT_EQ(AllConditionsPass(DisturbanceAdaptiveConditions(PaperGainSchedule().Evaluate(mp), mp,
                                                              model, s.disturbance_estimator)),
              hurwitz);
    EXPECT_TRUE(hurwitz);
  }
  // A rate the quintic's Hurwitz conditions reject is unstable in the matrix too.
  DisturbanceEstimatorParameters fast;
  fast.rate = Eigen::Vector3d(4.0, 4.0, 0.0);
  const LinearModelParameters model;
  const PositionGains gains = PaperGainSchedule().Evaluate(1.0);
  EXPECT_FALSE(AllConditionsPass(DisturbanceAdaptiveConditions(gains, 1.0, model, fast)));
  EXPECT_GT(
      DisturbanceAdaptiveClosedLoopMatrix(gains, 1.0, model, fast).eigenvalues().real().maxCoeff(),
      0.0);
  // The Lyapunov matrix of the stable loop (eq. 81 for the augmented state) is positive.
  DisturbanceEstimatorParameters nominal;
  const LyapunovSolution lyapunov =
      SolveContinuousLyapunov(DisturbanceAdaptiveClosedLoopMatrix(gains, 1.0, model, nominal));
  EXPECT_TRUE(lyapunov.unique);
  EXPECT_GT(lyapunov.min_eigenvalue, 0.0);
  EXPECT_LT(lyapunov.residual_norm, 1e-8);
}

TEST(ClosedLoopLinearizationTest, FrozenWrongEstimateMatchesTheMassErrorLoop) {
  // A frozen estimate m̂ ≠ m_p: the equilibrium sits at e_z* = MassErrorVerticalOffset and
  // the linearisation there is MassErrorClosedLoopMatrix (gains K(m̂), swing stiffness a/L).
  const double mp = 0.5;
  LinearModelParameters model;
  for (double estimate : {0.25, 1.0}) {
    Scenario s = HoverScenario(mp, 1000.0);
    s.initial_mass_estimate = estimate;
    const PositionGains k = PaperGainSchedule().Evaluate(estimate);
    const double ez = MassErrorVerticalOffset(k, mp, estimate, model);
    s.initial_position = kHoverPoint + Eigen::Vector3d(0, 0, ez);
    const HoverModel h = LinearizeHover(s, false);
    // The predicted offset is an equilibrium of the full nonlinear loop.
    EXPECT_LT(h.max_abs_xdot0, 1e-10) << estimate;
    const SlowSubsystem slow = SlowPart(h.a);
    const Matrix10d expected = MassErrorClosedLoopMatrix(k, mp, estimate, model);
    const double lag = 2.0 * s.attitude_damping_ratio / s.attitude_natural_frequency;
    const double r = expected.eigenvalues().cwiseAbs().maxCoeff();
    EXPECT_LT(testing::EigenvalueSetDistance(slow.eigenvalues, expected.eigenvalues()), lag * r * r)
        << estimate;
    EXPECT_LT((slow.matrix - expected).cwiseAbs().maxCoeff(), 4.0 * lag * r * r) << estimate;
  }
}

TEST(ClosedLoopLinearizationTest, HoverStabilityOverMassAtTheDefaultAttitudeBandwidth) {
  // The certificate judges A2 (perfect attitude); the hover loop with the scenario's default
  // attitude loop (ω = 30 rad/s, ζ = 0.9) has its own spectral abscissa. Both over the range.
  std::printf("%8s %14s %14s %14s\n", "m_p", "max Re A2", "max Re lin", "max Re hand");
  for (int i = 1; i <= 30; ++i) {
    const double mp = 0.05 * i;
    const Scenario s = HoverScenario(mp, 30.0);
    const double a2 = A2Eigenvalues(mp, s).real().maxCoeff();
    const double lin = LinearizeHover(s, false).a.eigenvalues().real().maxCoeff();
    const double hand = HandDerivedHoverMatrix(s).eigenvalues().real().maxCoeff();
    if (i % 2 == 0 || i == 1) std::printf("%8.2f %14.5f %14.5f %14.5f\n", mp, a2, lin, hand);
    EXPECT_NEAR(lin, hand, 1e-7) << mp;
    // Table 2 is Hurwitz for every m_p > 0 (docs/stability.md), and so is the hover loop.
    EXPECT_LT(a2, 0.0) << mp;
    EXPECT_LT(lin, 0.0) << mp;
  }
}

}  // namespace
}  // namespace slung
