#include "systems/disturbances/drag_disturbance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "systems/plant/slung_load_state.h"

namespace slung {
namespace {

TEST(DragDisturbanceTest, LinearPlusQuadraticOpposingVelocity) {
  const DragParameters p;  // μ1 = 0.172, μ2 = 0.0025
  std::mt19937 rng(1);
  std::normal_distribution<double> n(0.0, 3.0);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d v(n(rng), n(rng), n(rng));
    const Eigen::Vector3d f = DragDisturbance::Force(p, v);
    const double speed = v.norm();
    // |F| = μ1|v| + μ2|v|² along −v (eq. 94 read with the speed squared).
    EXPECT_NEAR(f.norm(), 0.172 * speed + 0.0025 * speed * speed, 1e-14);
    EXPECT_NEAR(f.normalized().dot(-v.normalized()), 1.0, 1e-14);
    EXPECT_LE(f.dot(v), 0.0);  // always dissipative
  }
}

TEST(DragDisturbanceTest, ZeroAndContinuouslyDifferentiableAtRest) {
  const DragParameters p;
  EXPECT_EQ(DragDisturbance::Force(p, Eigen::Vector3d::Zero()).norm(), 0.0);
  // Jacobian −μ1 I − μ2(|v| I + v vᵀ/|v|) → −μ1 I as v → 0 from every direction.
  for (const Eigen::Vector3d& dir : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0.3, -0.4, 0.5)}) {
    for (double eps : {1e-3, 1e-6, 1e-9}) {
      const Eigen::Vector3d v = eps * dir;
      const double h = eps * 1e-3;
      Eigen::Matrix3d jac;
      for (int j = 0; j < 3; ++j) {
        const Eigen::Vector3d dv = h * Eigen::Vector3d::Unit(j);
        jac.col(j) =
            (DragDisturbance::Force(p, v + dv) - DragDisturbance::Force(p, v - dv)) / (2 * h);
      }
      EXPECT_LT((jac + 0.172 * Eigen::Matrix3d::Identity()).norm(), 3 * 0.0025 * eps + 1e-6);
    }
  }
}

TEST(DragDisturbanceTest, BlockReadsVelocityAndWind) {
  DragParameters p;
  p.wind_input = true;
  DragDisturbance d(p);
  EXPECT_TRUE(d.GetOutputPort("force").direct_feedthrough());
  auto context = d.CreateDefaultContext();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(SlungLoadState::kSize);
  x.segment<3>(SlungLoadState::kVelocity) << 2.0, -1.0, 0.5;
  x.segment<3>(SlungLoadState::kPosition) << 9, 9, 9;  // must be ignored
  d.GetInputPort("state").FixValue(context.get(), x);
  d.GetInputPort("wind").FixValue(context.get(), Eigen::Vector3d(2.0, -1.0, 0.5));
  EXPECT_EQ(d.GetOutputPort("force").Eval(*context).norm(), 0.0);  // moving with the air
  d.GetInputPort("wind").FixValue(context.get(), Eigen::Vector3d(0, 0, 0));
  EXPECT_LT((d.GetOutputPort("force").Eval(*context) -
             DragDisturbance::Force(p, Eigen::Vector3d(2.0, -1.0, 0.5)))
                .norm(),
            1e-15);
  DragParameters bad;
  bad.linear = -1.0;
  EXPECT_THROW(DragDisturbance{bad}, std::invalid_argument);
}

TEST(DragDisturbanceTest, OnPayloadReadsPayloadVelocityRelativeToAir) {
  DragParameters p;
  p.wind_input = true;
  p.on_payload = true;
  p.linear = 0.0;
  p.quadratic = 0.01;
  DragDisturbance d(p, "payload_drag");
  EXPECT_THROW(d.GetInputPort("state"), std::exception);
  auto context = d.CreateDefaultContext();
  Eigen::VectorXd payload(6);
  payload << 7, 7, 7, 1.0, 0.0, -2.0;  // position must be ignored
  d.GetInputPort("payload").FixValue(context.get(), payload);
  d.GetInputPort("wind").FixValue(context.get(), Eigen::Vector3d(4.0, 0.0, 2.0));
  // Air-relative velocity (−3, 0, −4), speed 5: F = −μ2·5·(−3, 0, −4).
  const Eigen::VectorXd f = d.GetOutputPort("force").Eval(*context);
  EXPECT_NEAR(f[0], 0.15, 1e-15);
  EXPECT_NEAR(f[1], 0.0, 1e-15);
  EXPECT_NEAR(f[2], 0.2, 1e-15);
}

}  // namespace
}  // namespace slung
