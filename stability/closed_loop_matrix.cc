#include "stability/closed_loop_matrix.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace slung {
namespace {

using Matrix32d = Eigen::Matrix<double, 3, 2>;

// E = [e2 e3] with the paper's e2 = [0, 1, 0]ᵀ and e3 = [−1, 0, 0]ᵀ (text after eq. 56).
Matrix32d SwingDirections() {
  Matrix32d e;
  e << 0.0, -1.0, 1.0, 0.0, 0.0, 0.0;
  return e;
}

void CheckCableLength(double cable_length) {
  if (!(cable_length > 0.0) || !std::isfinite(cable_length)) {
    throw std::invalid_argument("closed-loop matrix: cable length must be positive and finite");
  }
}

// A2 with the coupling blocks multiplied by `coupling_sign` (−1: derived, +1: printed).
Matrix10d AssembleA2(const PositionGains& gains, double cable_length, double gravity,
                     double coupling_sign) {
  CheckCableLength(cable_length);
  const Matrix32d e = SwingDirections();
  const Eigen::Matrix3d kpq = gains.kpq.asDiagonal();
  const Eigen::Matrix3d kdq = gains.kdq.asDiagonal();
  const Eigen::Matrix2d kpl = gains.kpl.asDiagonal();
  const Eigen::Matrix2d kdl = gains.kdl.asDiagonal();
  constexpr int kP = ClosedLoopState::kPositionError;
  constexpr int kV = ClosedLoopState::kVelocityError;
  constexpr int kA = ClosedLoopState::kSwingAngle;
  constexpr int kW = ClosedLoopState::kSwingRate;

  Matrix10d a = Matrix10d::Zero();
  a.block<3, 3>(kP, kV).setIdentity();
  a.block<3, 3>(kV, kP) = -kpq;
  a.block<3, 3>(kV, kV) = -kdq;
  a.block<3, 2>(kV, kA) = coupling_sign * cable_length * e * kpl;
  a.block<3, 2>(kV, kW) = coupling_sign * cable_length * e * kdl;
  a.block<2, 2>(kA, kW).setIdentity();
  a.block<2, 3>(kW, kP) = coupling_sign * e.transpose() * kpq / cable_length;
  a.block<2, 3>(kW, kV) = coupling_sign * e.transpose() * kdq / cable_length;
  a.block<2, 2>(kW, kA) = -kpl - (gravity / cable_length) * Eigen::Matrix2d::Identity();
  a.block<2, 2>(kW, kW) = -kdl;
  return a;
}

}  // namespace

SwingBlockGains XBetaGains(const PositionGains& gains) {
  return {gains.kpq(0), gains.kdq(0), gains.kpl(1), gains.kdl(1)};
}

SwingBlockGains YAlphaGains(const PositionGains& gains) {
  return {gains.kpq(1), gains.kdq(1), gains.kpl(0), gains.kdl(0)};
}

Matrix10d ClosedLoopMatrix(const PositionGains& gains, double cable_length, double gravity) {
  return AssembleA2(gains, cable_length, gravity, -1.0);
}

Matrix10d PrintedClosedLoopMatrix(const PositionGains& gains, double cable_length, double gravity) {
  return AssembleA2(gains, cable_length, gravity, +1.0);
}

Eigen::Matrix4d SwingBlock(const SwingBlockGains& gains, double sign, double cable_length,
                           double swing_stiffness, double extra_coupling) {
  CheckCableLength(cable_length);
  const double l = cable_length;
  Eigen::Matrix4d a;
  // clang-format off
  a << 0.0, 1.0, 0.0, 0.0,
       -gains.kp_position, -gains.kd_position,
       -sign * l * gains.kp_swing + sign * extra_coupling, -sign * l * gains.kd_swing,
       0.0, 0.0, 0.0, 1.0,
       -sign * gains.kp_position / l, -sign * gains.kd_position / l,
       -gains.kp_swing - swing_stiffness, -gains.kd_swing;
  // clang-format on
  return a;
}

Eigen::Matrix4d XBetaBlock(const PositionGains& gains, double cable_length, double gravity) {
  return SwingBlock(XBetaGains(gains), -1.0, cable_length, gravity / cable_length, 0.0);
}

Eigen::Matrix4d YAlphaBlock(const PositionGains& gains, double cable_length, double gravity) {
  return SwingBlock(YAlphaGains(gains), +1.0, cable_length, gravity / cable_length, 0.0);
}

Eigen::Matrix2d VerticalBlock(const PositionGains& gains) {
  Eigen::Matrix2d a;
  a << 0.0, 1.0, -gains.kpq(2), -gains.kdq(2);
  return a;
}

QuarticCoefficients SwingBlockCharacteristicPolynomial(const SwingBlockGains& gains,
                                                       double cable_length, double swing_stiffness,
                                                       double extra_coupling) {
  CheckCableLength(cable_length);
  // det = (λ² + dλ + k)(λ² + d_Lλ + k_L + w) − (k_L + d_Lλ)(k + dλ) + (s/L)(k + dλ): the
  // product of the two couplings is (σL)(σ/L) = 1 whatever σ, and the λ²-terms of the
  // cross product cancel, leaving only the stiffness w + s/L in a1 and a0.
  const double effective = swing_stiffness + extra_coupling / cable_length;
  QuarticCoefficients c;
  c.a3 = gains.kd_position + gains.kd_swing;
  c.a2 = gains.kp_position + gains.kp_swing + swing_stiffness;
  c.a1 = effective * gains.kd_position;
  c.a0 = effective * gains.kp_position;
  return c;
}

QuarticCoefficients XBetaCharacteristicPolynomial(const PositionGains& gains, double cable_length,
                                                  double gravity) {
  return SwingBlockCharacteristicPolynomial(XBetaGains(gains), cable_length, gravity / cable_length,
                                            0.0);
}

QuarticCoefficients YAlphaCharacteristicPolynomial(const PositionGains& gains, double cable_length,
                                                   double gravity) {
  return SwingBlockCharacteristicPolynomial(YAlphaGains(gains), cable_length,
                                            gravity / cable_length, 0.0);
}

QuadraticCoefficients VerticalCharacteristicPolynomial(const PositionGains& gains) {
  return {gains.kdq(2), gains.kpq(2)};
}

double SpectralAbscissa(const Eigen::MatrixXd& a) {
  if (a.rows() != a.cols() || a.rows() == 0) {
    throw std::invalid_argument("SpectralAbscissa: matrix must be square and non-empty");
  }
  const Eigen::VectorXcd eigenvalues = a.eigenvalues();
  double abscissa = -std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < eigenvalues.size(); ++i) {
    abscissa = std::max(abscissa, eigenvalues(i).real());
  }
  return abscissa;
}

}  // namespace slung
