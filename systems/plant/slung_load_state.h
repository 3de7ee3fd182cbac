#pragma once

namespace slung {

/// Layout of the QuadrotorSlungLoadPlant state vector (also its "state" output), SI units.
///
///   [0,3)   p_q     quadrotor position in the inertial frame (z up), m
///   [3,6)   v_q     quadrotor velocity, m/s
///   [6,9)   n       unit cable direction from quadrotor to payload (the paper's p1), on S²
///   [9,12)  n_dot   its rate, tangent to S² (n · n_dot = 0), 1/s
///   [12,16) quat    attitude quaternion (w, x, y, z), body to inertial
///   [16,19) Omega   body angular velocity, rad/s
///
/// The payload is at p_l = p_q + L n. The paper's swing angles satisfy
/// n = p1 = [sin β, -cos β sin α, -cos β cos α] (eq. 2).
struct SlungLoadState {
  static constexpr int kPosition = 0;
  static constexpr int kVelocity = 3;
  static constexpr int kCableDirection = 6;
  static constexpr int kCableRate = 9;
  static constexpr int kQuaternion = 12;
  static constexpr int kAngularVelocity = 16;
  static constexpr int kSize = 19;
};

}  // namespace slung
