#include "systems/math/so3.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace slung {
namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Vector3d RandomUnit(std::mt19937* rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Vector3d v(n(*rng), n(*rng), n(*rng));
  return v.normalized();
}

TEST(So3Test, HatVeeAreInverseAndHatIsCrossProduct) {
  std::mt19937 rng(1);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d a = 3.0 * RandomUnit(&rng);
    const Eigen::Vector3d b = RandomUnit(&rng);
    EXPECT_LT((Hat(a) * b - a.cross(b)).norm(), 1e-15);
    EXPECT_LT((Vee(Hat(a)) - a).norm(), 1e-15);
    EXPECT_EQ((Hat(a) + Hat(a).transpose()).norm(), 0.0);
  }
}

TEST(So3Test, ExpMatchesAngleAxisAndIsARotation) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> angle(0.0, kPi);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d axis = RandomUnit(&rng);
    const double theta = angle(rng);
    const Eigen::Matrix3d r = ExpSO3(theta * axis);
    const Eigen::Matrix3d expected = Eigen::AngleAxisd(theta, axis).toRotationMatrix();
    EXPECT_LT((r - expected).norm(), 1e-14);
    EXPECT_LT((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), 1e-14);
    EXPECT_NEAR(r.determinant(), 1.0, 1e-14);
  }
  // The small-angle series branch agrees with the closed form across the switch.
  for (double theta : {1e-12, 1e-8, 0.99e-4, 1.01e-4, 1e-3}) {
    const Eigen::Vector3d axis = RandomUnit(&rng);
    const Eigen::Matrix3d expected = Eigen::AngleAxisd(theta, axis).toRotationMatrix();
    EXPECT_LT((ExpSO3(theta * axis) - expected).norm(), 1e-15);
    // The skew part sin θ n carries the small angle: relative accuracy there.
    EXPECT_LT((Vee(ExpSO3(theta * axis)) - std::sin(theta) * axis).norm(), 1e-15 * theta);
  }
}

TEST(So3Test, LogInvertsExpUpToPi) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> angle(0.0, kPi - 1e-9);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d w = angle(rng) * RandomUnit(&rng);
    EXPECT_LT((LogSO3(ExpSO3(w)) - w).norm(), 1e-12) << w.transpose();
  }
  // Right at the edge below π.
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d w = (kPi - 1e-9) * RandomUnit(&rng);
    EXPECT_LT((LogSO3(ExpSO3(w)) - w).norm(), 1e-12) << w.transpose();
  }
}

TEST(So3Test, LogNearIdentityHasRelativeAccuracy) {
  std::mt19937 rng(4);
  for (double theta : {0.0, 1e-15, 1e-12, 1e-9, 1e-8, 1e-6}) {
    for (int i = 0; i < 20; ++i) {
      const Eigen::Vector3d w = theta * RandomUnit(&rng);
      const Eigen::Vector3d log = LogSO3(ExpSO3(w));
      EXPECT_TRUE(log.allFinite());
      EXPECT_LE((log - w).norm(), 1e-14 * theta + 1e-300) << theta;
    }
  }
  EXPECT_EQ(LogSO3(Eigen::Matrix3d::Identity()).norm(), 0.0);
}

TEST(So3Test, LogAgreesWithEigenAngleAxis) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> angle(1e-3, kPi - 1e-3);
  for (int i = 0; i < 500; ++i) {
    const Eigen::Matrix3d r = Eigen::AngleAxisd(angle(rng), RandomUnit(&rng)).toRotationMatrix();
    const Eigen::AngleAxisd aa(r);
    EXPECT_LT((LogSO3(r) - aa.angle() * aa.axis()).norm(), 1e-11);
    EXPECT_NEAR(RotationAngle(r), aa.angle(), 1e-11);
  }
}

TEST(So3Test, LogAtExactlyPi) {
  // Rotations by π about coordinate axes and diagonals are exact in floating point.
  const Eigen::Vector3d axes[] = {{1, 0, 0},
                                  {0, 1, 0},
                                  {0, 0, 1},
                                  Eigen::Vector3d(1, 1, 0).normalized(),
                                  Eigen::Vector3d(1, -1, 1).normalized(),
                                  Eigen::Vector3d(0, -2, 1).normalized()};
  for (const Eigen::Vector3d& axis : axes) {
    // R = 2 n nᵀ − I is the exact π rotation.
    const Eigen::Matrix3d r = 2.0 * axis * axis.transpose() - Eigen::Matrix3d::Identity();
    const Eigen::Vector3d log = LogSO3(r);
    ASSERT_TRUE(log.allFinite());
    EXPECT_NEAR(log.norm(), kPi, 1e-12);
    // Either sign of the axis is a valid logarithm at π; both exponentiate back to R.
    EXPECT_NEAR(std::abs(log.normalized().dot(axis)), 1.0, 1e-12);
    EXPECT_LT((ExpSO3(log) - r).norm(), 1e-12);
  }
}

TEST(So3Test, QuaternionRoundTripAndProduct) {
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> angle(0.0, kPi);
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector3d w1 = angle(rng) * RandomUnit(&rng);
    const Eigen::Vector3d w2 = angle(rng) * RandomUnit(&rng);
    const Eigen::Vector4d q1 = QuaternionExp(w1);
    const Eigen::Vector4d q2 = QuaternionExp(w2);
    EXPECT_LT((QuaternionToRotation(q1) - ExpSO3(w1)).norm(), 1e-14);
    // Rotation of a product is the product of rotations.
    EXPECT_LT((QuaternionToRotation(QuaternionProduct(q1, q2)) - ExpSO3(w1) * ExpSO3(w2)).norm(),
              1e-13);
    // R -> q -> R, and q is recovered up to sign (w ≥ 0 chosen).
    const Eigen::Vector4d back = RotationToQuaternion(ExpSO3(w1));
    EXPECT_GE(back(0), 0.0);
    EXPECT_LT(std::min((back - q1).norm(), (back + q1).norm()), 1e-13);
    // Matches Eigen's quaternion (x, y, z, w storage there).
    const Eigen::Quaterniond eq(Eigen::AngleAxisd(w1.norm(), w1.normalized()));
    EXPECT_LT((QuaternionToRotation(Eigen::Vector4d(eq.w(), eq.x(), eq.y(), eq.z())) -
               eq.toRotationMatrix())
                  .norm(),
              1e-14);
  }
  // Non-unit input is normalised.
  EXPECT_LT(
      (QuaternionToRotation(Eigen::Vector4d(2, 0, 0, 0)) - Eigen::Matrix3d::Identity()).norm(),
      1e-15);
}

}  // namespace
}  // namespace slung
