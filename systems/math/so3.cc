#include "systems/math/so3.h"

#include <algorithm>
#include <cmath>

namespace slung {

Eigen::Matrix3d Hat(const Eigen::Vector3d& a) {
  Eigen::Matrix3d m;
  m << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return m;
}

Eigen::Vector3d Vee(const Eigen::Matrix3d& m) {
  return 0.5 * Eigen::Vector3d(m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1));
}

Eigen::Matrix3d ExpSO3(const Eigen::Vector3d& w) {
  const double theta2 = w.squaredNorm();
  const double theta = std::sqrt(theta2);
  double a;  // sin θ / θ
  double b;  // (1 − cos θ) / θ²
  if (theta < 1e-4) {
    // Truncation error of both series is below θ⁴/120 < 1e-18.
    a = 1.0 - theta2 / 6.0;
    b = 0.5 - theta2 / 24.0;
  } else {
    a = std::sin(theta) / theta;
    const double s = std::sin(0.5 * theta) / theta;
    b = 2.0 * s * s;  // avoids the cancellation in 1 − cos θ
  }
  const Eigen::Matrix3d w_hat = Hat(w);
  return Eigen::Matrix3d::Identity() + a * w_hat + b * w_hat * w_hat;
}

Eigen::Vector4d RotationToQuaternion(const Eigen::Matrix3d& r) {
  const double trace = r.trace();
  Eigen::Vector4d q;
  // Pick the largest of 4w², 4x², 4y², 4z² (each minus one) as pivot.
  const double pivots[4] = {trace, r(0, 0) - r(1, 1) - r(2, 2), r(1, 1) - r(0, 0) - r(2, 2),
                            r(2, 2) - r(0, 0) - r(1, 1)};
  int k = 0;
  for (int i = 1; i < 4; ++i) {
    if (pivots[i] > pivots[k]) k = i;
  }
  const double s = 2.0 * std::sqrt(std::max(1.0 + pivots[k], 0.0));  // 4 |q_k|
  switch (k) {
    case 0:
      q << 0.25 * s, (r(2, 1) - r(1, 2)) / s, (r(0, 2) - r(2, 0)) / s, (r(1, 0) - r(0, 1)) / s;
      break;
    case 1:
      q << (r(2, 1) - r(1, 2)) / s, 0.25 * s, (r(0, 1) + r(1, 0)) / s, (r(0, 2) + r(2, 0)) / s;
      break;
    case 2:
      q << (r(0, 2) - r(2, 0)) / s, (r(0, 1) + r(1, 0)) / s, 0.25 * s, (r(1, 2) + r(2, 1)) / s;
      break;
    default:
      q << (r(1, 0) - r(0, 1)) / s, (r(0, 2) + r(2, 0)) / s, (r(1, 2) + r(2, 1)) / s, 0.25 * s;
      break;
  }
  if (q(0) < 0.0) q = -q;
  return q / q.norm();
}

Eigen::Vector3d LogSO3(const Eigen::Matrix3d& r) {
  const Eigen::Vector4d q = RotationToQuaternion(r);
  const double w = q(0);  // cos(θ/2) ≥ 0
  const Eigen::Vector3d v = q.tail<3>();
  const double s = v.norm();  // sin(θ/2)
  double factor;              // θ / sin(θ/2)
  if (s < 1e-8) {
    // θ = 2 atan(s / w); series in s/w, w ≈ 1 here. Error below (s/w)⁴ < 1e-32.
    const double t2 = (s * s) / (w * w);
    factor = 2.0 / w * (1.0 - t2 / 3.0);
  } else {
    factor = 2.0 * std::atan2(s, w) / s;
  }
  return factor * v;
}

double RotationAngle(const Eigen::Matrix3d& r) {
  const Eigen::Vector4d q = RotationToQuaternion(r);
  return 2.0 * std::atan2(q.tail<3>().norm(), q(0));
}

Eigen::Matrix3d QuaternionToRotation(const Eigen::Vector4d& q_in) {
  const Eigen::Vector4d q = q_in / q_in.norm();
  const double w = q(0), x = q(1), y = q(2), z = q(3);
  Eigen::Matrix3d r;
  r << 1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - w * z), 2.0 * (x * z + w * y),
      2.0 * (x * y + w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - w * x),
      2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y);
  return r;
}

Eigen::Vector4d QuaternionProduct(const Eigen::Vector4d& a, const Eigen::Vector4d& b) {
  const double aw = a(0);
  const double bw = b(0);
  const Eigen::Vector3d av = a.tail<3>();
  const Eigen::Vector3d bv = b.tail<3>();
  Eigen::Vector4d out;
  out(0) = aw * bw - av.dot(bv);
  out.tail<3>() = aw * bv + bw * av + av.cross(bv);
  return out;
}

Eigen::Vector4d QuaternionExp(const Eigen::Vector3d& w) {
  const double theta = w.norm();
  Eigen::Vector4d q;
  q(0) = std::cos(0.5 * theta);
  // sin(θ/2)/θ → 1/2 − θ²/48 as θ → 0.
  const double k = theta < 1e-4 ? 0.5 - theta * theta / 48.0 : std::sin(0.5 * theta) / theta;
  q.tail<3>() = k * w;
  return q;
}

}  // namespace slung
