// The sliding-mode baseline: closed-form surface design, the match to the var-param closed
// loop, the equivalent control against the plant model, hover equilibrium and the boundary
// layer in closed loop.
#include "systems/baseline/sliding_mode_controller.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <memory>
#include <random>
#include <stdexcept>
#include <vector>

#include "closed_loop/closed_loop.h"
#include "config/smc_setup.h"
#include "stability/closed_loop_matrix.h"
#include "systems/baseline/sliding_mode_design.h"
#include "systems/controllers/geometric_attitude_controller.h"
#include "systems/controllers/paper_gain_schedule.h"
#include "systems/disturbances/drag_disturbance.h"
#include "systems/estimators/mass_estimator.h"
#include "systems/framework/diagram_builder.h"
#include "systems/plant/quadrotor_slung_load_plant.h"
#include "systems/plant/slung_load_dynamics.h"
#include "systems/primitives/constant_vector_source.h"
#include "systems/primitives/vector_log_sink.h"
#include "systems/simulation/simulator.h"
#include "systems/trajectories/helix_trajectory.h"
#include "systems/trajectories/set_point_trajectory.h"
#include "tests/common/allocation_counter.h"

namespace slung {
namespace {

constexpr double kG = 9.81;
constexpr double kL = 1.0;

SlidingModeDesign ManualDesign() {
  SlidingModeDesign d;
  d.position_bandwidth = 0.8;
  d.swing_frequency = 2.5;
  d.swing_damping = 0.3;
  d.horizontal_reaching_rate = 3.0;
  d.vertical_bandwidth = 1.5;
  d.vertical_reaching_rate = 5.0;
  d.switching_gain = Eigen::Vector3d(1.0, 1.2, 5.0);
  return d;
}

// Sorted roots of a polynomial given highest power first.
std::vector<std::complex<double>> Roots(const Eigen::VectorXd& c) {
  const int n = static_cast<int>(c.size()) - 1;
  Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(n, n);
  for (int j = 0; j < n; ++j) companion(0, j) = -c[j + 1] / c[0];
  for (int i = 1; i < n; ++i) companion(i, i - 1) = 1.0;
  const Eigen::VectorXcd e = Eigen::EigenSolver<Eigen::MatrixXd>(companion, false).eigenvalues();
  std::vector<std::complex<double>> r(e.data(), e.data() + e.size());
  std::sort(r.begin(), r.end(), [](auto a, auto b) {
    return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
  });
  return r;
}

std::vector<std::complex<double>> SortedEigenvalues(const Eigen::MatrixXd& a) {
  const Eigen::VectorXcd e = Eigen::EigenSolver<Eigen::MatrixXd>(a, false).eigenvalues();
  std::vector<std::complex<double>> r(e.data(), e.data() + e.size());
  std::sort(r.begin(), r.end(), [](auto a, auto b) {
    return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
  });
  return r;
}

void ExpectSameSpectrum(const std::vector<std::complex<double>>& a,
                        const std::vector<std::complex<double>>& b, double tol) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(a[i].real(), b[i].real(), tol) << i;
    EXPECT_NEAR(std::abs(a[i].imag()), std::abs(b[i].imag()), tol) << i;
  }
}

SlidingModeControlLaw::StateVector Hover(const Eigen::Vector3d& p) {
  return SlungLoadDynamics::MakeState(p, Eigen::Vector3d::Zero(),
                                      SlungLoadDynamics::SwingVector::Zero());
}

// The in-layer law, linearised numerically from Compute() at hover, closed around the
// acceleration-commanded plant ë = v, θ̈ = −(g/L)θ − v/L (the quadrotor as a pivot whose
// acceleration the controller sets; docs/baseline.md §2), has the poles the design asked for.
TEST(SlidingModeDesignTest, ClosedFormGainsPlaceTheInLayerPoles) {
  const SlidingModeDesign d = ManualDesign();
  const SlidingModeControlLaw smc(ControllerModel{}, DesignSlidingModeGains(d, kL, kG));
  const Eigen::Vector3d p0(0.2, -0.3, 1.0);
  ReferenceSample ref;
  ref.position = p0;
  const double mass = 0.7;
  // Perturb (e, ė, θ, θ̇) of each horizontal axis; θ_x = β, θ_y = −α.
  for (int axis = 0; axis < 2; ++axis) {
    Eigen::Matrix<double, 1, 4> gain;
    for (int j = 0; j < 4; ++j) {
      const double h = 1e-6;
      double v[2];
      for (int side = 0; side < 2; ++side) {
        const double delta = side == 0 ? h : -h;
        Eigen::Vector3d pos = p0, vel = Eigen::Vector3d::Zero();
        SlungLoadDynamics::SwingVector swing = SlungLoadDynamics::SwingVector::Zero();
        const double angle_sign = axis == 0 ? 1.0 : -1.0;  // θ_y = −α
        if (j == 0) pos[axis] += delta;
        if (j == 1) vel[axis] += delta;
        if (j == 2) swing[axis == 0 ? 1 : 0] = angle_sign * delta;
        if (j == 3) swing[axis == 0 ? 3 : 2] = angle_sign * delta;
        PositionControlOutput out;
        smc.Compute(SlungLoadDynamics::MakeState(pos, vel, swing), ref, mass, &out);
        v[side] = out.u_q[axis];
      }
      gain(j) = (v[0] - v[1]) / (2.0 * h);
    }
    Eigen::Matrix4d a = Eigen::Matrix4d::Zero();
    a(0, 1) = 1.0;
    a.row(1) = gain;
    a(2, 3) = 1.0;
    a.row(3) = -gain / kL;
    a(3, 2) -= kG / kL;
    ExpectSameSpectrum(SortedEigenvalues(a), Roots(SmcHorizontalPolynomial(d)), 1e-5);
  }
  // Vertical: v_z = −(λ_z + κ_z) ė_z − λ_z κ_z e_z inside the layer.
  const SlidingModeGains g = DesignSlidingModeGains(d, kL, kG);
  PositionControlOutput up, down;
  smc.Compute(Hover(p0 + Eigen::Vector3d(0, 0, 1e-6)), ref, mass, &up);
  smc.Compute(Hover(p0 - Eigen::Vector3d(0, 0, 1e-6)), ref, mass, &down);
  const double kappa_z = g.switching_gain.z() / g.boundary_layer.z();
  EXPECT_NEAR((up.u_q.z() - down.u_q.z()) / 2e-6, -d.vertical_bandwidth * kappa_z, 1e-6);
  EXPECT_NEAR(kappa_z, d.vertical_reaching_rate, 1e-12);
}

// MatchVarParamAtHover gives the SMC exactly the var-param controller's linearised closed loop,
// checked against the eigenvalues of design/'s A2 blocks (an independent derivation).
TEST(SlidingModeDesignTest, MatchGivesTheVarParamClosedLoopAtHover) {
  const PaperGainSchedule schedule;
  for (double m : {0.5, 0.75, 1.0}) {
    const PositionGains k = schedule.Evaluate(m);
    const SlidingModeDesign d = MatchVarParamAtHover(k, kL, kG, Eigen::Vector3d::Ones());
    const auto expected = SortedEigenvalues(XBetaBlock(k, kL, kG));
    ExpectSameSpectrum(Roots(SmcHorizontalPolynomial(d)), expected, 1e-9);
    ExpectSameSpectrum(Roots(VarParamHorizontalPolynomial(k, kL, kG)), expected, 1e-9);
    ExpectSameSpectrum(Roots(SmcHorizontalPolynomial(d)), SortedEigenvalues(YAlphaBlock(k, kL, kG)),
                       1e-9);
    EXPECT_LT(d.position_bandwidth, d.horizontal_reaching_rate);  // slow pole on the surface
    EXPECT_GT(d.swing_damping, 0.0);
    EXPECT_LT(d.swing_damping, 1.0);
    const auto vertical = SortedEigenvalues(VerticalBlock(k));
    EXPECT_NEAR(vertical[0].real(), -d.vertical_reaching_rate, 1e-9);
    EXPECT_NEAR(vertical[1].real(), -d.vertical_bandwidth, 1e-9);
  }
  PositionGains unstable = schedule.Evaluate(0.5);
  unstable.kdq.x() = -1.0;
  EXPECT_THROW(MatchVarParamAtHover(unstable, kL, kG, Eigen::Vector3d::Ones()),
               std::invalid_argument);
}

TEST(SlidingModeDesignTest, RejectsBadDesigns) {
  SlidingModeDesign d = ManualDesign();
  d.swing_damping = 1.0;
  EXPECT_THROW(DesignSlidingModeGains(d, kL, kG), std::invalid_argument);
  d = ManualDesign();
  d.switching_gain.z() = 0.0;
  EXPECT_THROW(DesignSlidingModeGains(d, kL, kG), std::invalid_argument);
  d = ManualDesign();
  d.position_bandwidth = -1.0;
  EXPECT_THROW(DesignSlidingModeGains(d, kL, kG), std::invalid_argument);
  SlidingModeGains g = DesignSlidingModeGains(ManualDesign(), kL, kG);
  g.swing_rate = kL;  // M singular at hover
  EXPECT_THROW(SlidingModeController(ControllerModel{}, g), std::invalid_argument);
  g = DesignSlidingModeGains(ManualDesign(), kL, kG);
  g.boundary_layer.x() = 0.0;
  EXPECT_THROW(SlidingModeController(ControllerModel{}, g), std::invalid_argument);
}

// The equivalent control is exact for the plant model: with m̂ = m_p and the attitude at R_d,
// ṡ computed from the plant's own equations of motion (SlungLoadDynamics, Cartesian
// Newton–Euler) equals the reaching law −K sat(s/φ), at random nonlinear states on a helix
// reference, inside and outside the layer.
TEST(SlidingModeControllerTest, SurfaceFollowsTheReachingLawOnThePlantModel) {
  const SlidingModeDesign d = ManualDesign();
  const SlidingModeGains g = DesignSlidingModeGains(d, kL, kG);
  const SlidingModeControlLaw smc(ControllerModel{}, g);
  HelixParameters hp;
  const HelixTrajectory helix(hp);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int outside = 0, inside = 0;
  for (double mass : {0.5, 1.0}) {
    SlungLoadParameters params;
    params.payload_mass = mass;
    const SlungLoadDynamics plant(params);
    for (int trial = 0; trial < 200; ++trial) {
      const double t = 10.0 * (u(rng) + 1.0);
      const double scale = trial % 2 == 0 ? 1.0 : 0.05;  // half the states near the layer
      const Eigen::Vector3d p =
          helix.Evaluate(t).position + scale * Eigen::Vector3d(u(rng), u(rng), u(rng));
      const Eigen::Vector3d v =
          helix.Evaluate(t).velocity + scale * Eigen::Vector3d(u(rng), u(rng), u(rng));
      const SlungLoadDynamics::SwingVector swing(0.5 * u(rng) * scale, 0.5 * u(rng) * scale,
                                                 u(rng) * scale, u(rng) * scale);
      SlungLoadDynamics::StateVector x = SlungLoadDynamics::MakeState(p, v, swing);
      PositionControlOutput out;
      smc.Compute(x, helix.Evaluate(t), mass, &out);
      const Eigen::Quaterniond q(out.desired_attitude);
      x.segment<4>(SlungLoadState::kQuaternion) << q.w(), q.x(), q.y(), q.z();
      SlungLoadInput input;
      input.thrust = out.thrust;
      const SlungLoadDynamics::StateVector xdot = plant.Derivative(x, input);
      // Central difference of s along the flow (s does not depend on the attitude).
      const double h = 1e-5;
      PositionControlOutput ahead, behind;
      smc.Compute(x + h * xdot, helix.Evaluate(t + h), mass, &ahead);
      smc.Compute(x - h * xdot, helix.Evaluate(t - h), mass, &behind);
      const Eigen::Vector3d s_dot = (ahead.surface - behind.surface) / (2.0 * h);
      for (int i = 0; i < 3; ++i) {
        const double ratio = out.surface[i] / g.boundary_layer[i];
        (std::abs(ratio) > 1.0 ? outside : inside)++;
        const double expected = -g.switching_gain[i] * std::clamp(ratio, -1.0, 1.0);
        EXPECT_NEAR(s_dot[i], expected, 1e-5 * (1.0 + std::abs(expected)))
            << "mass " << mass << " trial " << trial << " axis " << i;
      }
    }
  }
  EXPECT_GT(outside, 100);
  EXPECT_GT(inside, 100);
}

TEST(SlidingModeControllerTest, ComputeDoesNotAllocate) {
  if (!test::kAllocationCounting) GTEST_SKIP() << "allocation counting disabled";
  const SlidingModeControlLaw smc(ControllerModel{},
                                  DesignSlidingModeGains(ManualDesign(), kL, kG));
  const SlidingModeControlLaw::StateVector x =
      SlungLoadDynamics::MakeState(Eigen::Vector3d(0.1, 0.2, 0.3), Eigen::Vector3d(0.3, -0.1, 0.2),
                                   SlungLoadDynamics::SwingVector(0.1, 0.2, -0.3, 0.1));
  ReferenceSample ref;
  PositionControlOutput out;
  double sink = 0.0;
  const long before = test::AllocationCount();
  for (int i = 0; i < 100; ++i) {
    smc.Compute(x, ref, 0.01 * i, &out);
    sink += out.thrust + out.surface.sum();
  }
  EXPECT_EQ(test::AllocationCount() - before, 0);
  EXPECT_TRUE(std::isfinite(sink));
}

// Hovering at the set point with the payload hanging still and m̂ = m_p: the SMC closed loop
// (scenario assembly: shaper, SMC, mass estimator, attitude controller, drag) stays put.
TEST(SlidingModeControllerTest, HoverIsAnEquilibriumOfTheClosedLoop) {
  for (double mass : {0.5, 1.0}) {
    Scenario s;
    s.controller = ControllerType::kSmc;
    s.gain_schedule = std::make_shared<PaperGainSchedule>();
    s.vehicle.payload_mass = mass;
    s.initial_position = Eigen::Vector3d(0.3, -0.2, 1.0);
    s.trajectory.set_point = s.initial_position;
    s.initial_mass_estimate = mass;
    s.duration = 10.0;
    ClosedLoop loop = BuildClosedLoop(s, /*log=*/true);
    Simulator sim(*loop.diagram, nullptr, s.integrator);
    sim.AdvanceTo(s.duration);
    const TimeSeries& log = loop.logger->FindLog(sim.get_context());
    double worst_position = 0.0, worst_swing = 0.0, worst_thrust = 0.0;
    const double weight = (s.vehicle.quadrotor_mass + mass) * s.vehicle.gravity;
    for (int k = 0; k < log.size(); ++k) {
      for (int i = 0; i < 3; ++i) {
        worst_position =
            std::max(worst_position, std::abs(log.value(k, i) - s.initial_position[i]));
      }
      worst_swing = std::max({worst_swing, std::abs(log.value(k, log.ColumnIndex("alpha"))),
                              std::abs(log.value(k, log.ColumnIndex("beta")))});
      worst_thrust =
          std::max(worst_thrust, std::abs(log.value(k, log.ColumnIndex("thrust")) - weight));
    }
    EXPECT_LT(worst_position, 1e-9) << mass;
    EXPECT_LT(worst_swing, 1e-9) << mass;
    EXPECT_LT(worst_thrust, 1e-9 * weight) << mass;
    EXPECT_NEAR(log.value(log.size() - 1, log.ColumnIndex("m_hat")), mass, 1e-9);
  }
}

// The ZVD shaper designed on the SMC's closed-loop swing mode (ω_s, ζ_s of the design) removes
// that mode from the response to a small step (in the layer, so the loop is linear): after the
// last impulse the swing no longer oscillates (only the real poles' tail is left), whereas the
// unshaped step leaves it ringing.
TEST(SlidingModeControllerTest, ShaperOnTheClosedLoopSwingModeRemovesTheRingingAfterAStep) {
  struct Response {
    double residual = 0.0;  // max |β| after the ZVD's last impulse
    int sign_changes = 0;
  };
  auto scenario = [](SmcSpec::Shaper shaper) {
    Scenario s;
    s.controller = ControllerType::kSmc;
    s.gain_schedule = std::make_shared<PaperGainSchedule>();
    s.vehicle.payload_mass = 0.75;
    s.initial_mass_estimate = 0.75;
    s.drag_enabled = false;
    s.trajectory.set_point = Eigen::Vector3d(0.05, 0.0, 0.0);
    s.duration = 10.0;
    s.log_period = 0.005;
    s.smc.shaper = shaper;
    return s;
  };
  const ResolvedShaper zvd = ResolveSmcShaper(scenario(SmcSpec::Shaper::kZvd));
  const SlidingModeDesign design = ResolveSmcDesign(scenario(SmcSpec::Shaper::kZvd));
  EXPECT_DOUBLE_EQ(zvd.frequency, design.swing_frequency);
  EXPECT_DOUBLE_EQ(zvd.damping, design.swing_damping);
  const double window = zvd.impulses.times.back();
  auto fly = [&](SmcSpec::Shaper shaper) {
    const Scenario s = scenario(shaper);
    ClosedLoop loop = BuildClosedLoop(s, true);
    Simulator sim(*loop.diagram, nullptr, s.integrator);
    sim.AdvanceTo(s.duration);
    const TimeSeries& log = loop.logger->FindLog(sim.get_context());
    const int beta = log.ColumnIndex("beta");
    Response r;
    double previous = 0.0;
    for (int k = 0; k < log.size(); ++k) {
      if (log.time(k) < window) continue;
      const double b = log.value(k, beta);
      r.residual = std::max(r.residual, std::abs(b));
      if (previous != 0.0 && b * previous < 0.0) ++r.sign_changes;
      previous = b;
    }
    return r;
  };
  const Response shaped = fly(SmcSpec::Shaper::kZvd);
  const Response unshaped = fly(SmcSpec::Shaper::kNone);
  EXPECT_GT(window, 1.0);
  EXPECT_EQ(shaped.sign_changes, 0);
  EXPECT_GE(unshaped.sign_changes, 2);
  EXPECT_LT(shaped.residual, 0.4 * unshaped.residual);
}

struct LayerRun {
  TimeSeries surface;  // s (3)
  Eigen::Vector3d layer;
};

// Plant + SMC (unshaped set point) + mass estimator + attitude controller + drag, logging s.
LayerRun FlyAndLogSurface(double payload_mass, double initial_estimate,
                          const Eigen::Vector3d& initial_velocity,
                          const SlungLoadDynamics::SwingVector& swing) {
  SlungLoadParameters params;
  params.payload_mass = payload_mass;
  const PaperGainSchedule schedule;
  const SlidingModeDesign design =
      MatchVarParamAtHover(schedule.Evaluate(0.75), kL, kG, SlidingModeDesign{}.switching_gain);
  const SlidingModeGains gains = DesignSlidingModeGains(design, kL, kG);
  DiagramBuilder b;
  auto* plant = b.AddSystem<QuadrotorSlungLoadPlant>(
      params, SlungLoadDynamics::MakeState(Eigen::Vector3d::Zero(), initial_velocity, swing));
  auto* trajectory = b.AddSystem<SetPointTrajectory>(Eigen::Vector3d(1.0, 1.0, 1.0));
  auto* smc = b.AddSystem<SlidingModeController>(ControllerModel{}, gains);
  MassEstimatorOptions eo;
  eo.initial_estimate = initial_estimate;
  auto* estimator = b.AddSystem<MassEstimator>(schedule, eo);
  auto* attitude = b.AddSystem<GeometricAttitudeController>();
  auto* drag = b.AddSystem<DragDisturbance>(DragParameters{});
  auto* payload_force = b.AddSystem<ConstantVectorSource>(Eigen::VectorXd::Zero(3), "fl");
  auto* log = b.AddSystem<VectorLogSink>(3, 1e-3, std::vector<std::string>{"sx", "sy", "sz"});
  b.Connect(plant->state_output(), smc->GetInputPort("state"));
  b.Connect(trajectory->get_output_port(), smc->GetInputPort("reference"));
  b.Connect(estimator->GetOutputPort("mass_estimate"), smc->GetInputPort("mass_estimate"));
  b.Connect(smc->GetOutputPort("u_q"), estimator->GetInputPort("u_q"));
  b.Connect(plant->state_output(), attitude->GetInputPort("state"));
  b.Connect(smc->GetOutputPort("desired_attitude"), attitude->GetInputPort("desired_attitude"));
  b.Connect(smc->GetOutputPort("thrust"), plant->thrust_input());
  b.Connect(attitude->GetOutputPort("torque"), plant->torque_input());
  b.Connect(plant->state_output(), drag->GetInputPort("state"));
  b.Connect(drag->GetOutputPort("force"), plant->force_quadrotor_input());
  b.Connect(payload_force->get_output_port(), plant->force_payload_input());
  b.Connect(smc->GetOutputPort("surface"), log->get_input_port());
  auto diagram = b.Build();
  Simulator sim(*diagram);
  sim.AdvanceTo(15.0);
  return {log->FindLog(sim.get_context()), gains.boundary_layer};
}

// Starting well outside the boundary layer (a velocity error, a swinging payload, an
// underestimated payload), every surface reaches its layer |s_i| ≤ φ_i and then stays in it:
// the switching gain K exceeds the model error the layer has to absorb (mass error, drag,
// attitude lag), so ṡ·sign(s) < 0 on the layer's edge.
TEST(SlidingModeControllerTest, SurfaceStaysInTheBoundaryLayerAfterReaching) {
  struct Case {
    double mass, estimate;
    Eigen::Vector3d velocity;
    SlungLoadDynamics::SwingVector swing;
  };
  const std::vector<Case> cases = {
      {0.5, 0.5, Eigen::Vector3d(1.5, -1.0, 3.0), SlungLoadDynamics::SwingVector(0.3, -0.2, 0, 0)},
      {1.0, 0.6, Eigen::Vector3d(-2.0, 1.5, -1.5),
       SlungLoadDynamics::SwingVector(-0.2, 0.3, 0.5, 0)},
  };
  for (const Case& c : cases) {
    const LayerRun run = FlyAndLogSurface(c.mass, c.estimate, c.velocity, c.swing);
    const TimeSeries& s = run.surface;
    ASSERT_GT(s.size(), 1000);
    for (int i = 0; i < 3; ++i) {
      EXPECT_GT(std::abs(s.value(0, i)), 1.5 * run.layer[i]) << "axis " << i << " starts inside";
      int reach = -1;
      for (int k = 0; k < s.size(); ++k) {
        if (std::abs(s.value(k, i)) <= run.layer[i]) {
          reach = k;
          break;
        }
      }
      ASSERT_GE(reach, 0) << "axis " << i << " never reaches its layer";
      EXPECT_LT(s.time(reach), 5.0) << "axis " << i;
      double worst = 0.0;
      for (int k = reach; k < s.size(); ++k) {
        worst = std::max(worst, std::abs(s.value(k, i)) / run.layer[i]);
      }
      EXPECT_LE(worst, 1.0 + 1e-6)
          << "axis " << i << " leaves the layer after t = " << s.time(reach);
      // And the layer is not trivially large: s decays well inside it by the end.
      EXPECT_LT(std::abs(s.value(s.size() - 1, i)), 0.05 * run.layer[i]) << "axis " << i;
    }
  }
}

}  // namespace
}  // namespace slung
