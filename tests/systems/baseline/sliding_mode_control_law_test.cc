// The sliding-mode law: its equivalent control is exact on the plant model, and it does not
// allocate.
#include "systems/baseline/sliding_mode_control_law.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "systems/baseline/sliding_mode_design.h"
#include "systems/plant/slung_load_dynamics.h"
#include "systems/trajectories/helix_trajectory.h"
#include "tests/common/allocation_counter.h"
#include "tests/systems/baseline/manual_sliding_mode_design.h"

namespace slung {
namespace {

using test::ManualDesign;
constexpr double kG = test::kSmcGravity;
constexpr double kL = test::kSmcCableLength;

// The equivalent control is exact for the plant model: with m̂ = m_p and the attitude at R_d,
// ṡ computed from the plant's own equations of motion (SlungLoadDynamics, Cartesian
// Newton–Euler) equals the reaching law −K sat(s/φ), at random nonlinear states on a helix
// reference, inside and outside the layer.
TEST(SlidingModeControlLawTest, SurfaceFollowsTheReachingLawOnThePlantModel) {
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

TEST(SlidingModeControlLawTest, ComputeDoesNotAllocate) {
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

}  // namespace
}  // namespace slung
