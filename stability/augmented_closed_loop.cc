#include "stability/augmented_closed_loop.h"

#include <cmath>
#include <stdexcept>

namespace slung {
namespace {

void CheckModel(const LinearModelParameters& model, double payload_mass) {
  if (!(model.quadrotor_mass > 0.0) || !(model.cable_length > 0.0) || !(model.gravity > 0.0) ||
      !std::isfinite(model.quadrotor_mass) || !std::isfinite(model.cable_length) ||
      !std::isfinite(model.gravity)) {
    throw std::invalid_argument(
        "linear model: quadrotor mass, cable length and gravity must be positive and finite");
  }
  if (!(payload_mass >= 0.0) || !std::isfinite(payload_mass)) {
    throw std::invalid_argument("linear model: payload mass must be non-negative and finite");
  }
}

// The mass-error quantities of MassErrorClosedLoopMatrix.
struct MassError {
  double delta;  // (m̂ − m_p)/M: the relative thrust error along the cable
  double a;      // g M / M̂: the specific thrust at the offset hover, m/s²
  double s;      // δ a: the in-plane force from tilting a mismatched thrust, m/s²
};

MassError ComputeMassError(double payload_mass, double estimate,
                           const LinearModelParameters& model) {
  CheckModel(model, payload_mass);
  if (!(model.quadrotor_mass + estimate > 0.0) || !std::isfinite(estimate)) {
    throw std::invalid_argument("mass-error model: m_q + m̂ must be positive");
  }
  const double m = model.quadrotor_mass + payload_mass;
  const double m_hat = model.quadrotor_mass + estimate;
  MassError e;
  e.delta = (estimate - payload_mass) / m;
  e.a = model.gravity * m / m_hat;
  e.s = e.delta * e.a;
  return e;
}

}  // namespace

double EstimatorSignValue(EstimatorSign sign) {
  return sign == EstimatorSign::kPrinted ? -1.0 : 1.0;
}

Eigen::Matrix3d VerticalEstimatorMatrix(const PositionGains& gains, double payload_mass,
                                        const LinearModelParameters& model, EstimatorSign sign) {
  CheckModel(model, payload_mass);
  const double total_mass = model.quadrotor_mass + payload_mass;
  const double s = EstimatorSignValue(sign) * gains.km;
  Eigen::Matrix3d a;
  // clang-format off
  a << 0.0, 1.0, 0.0,
       -gains.kpq(2), -gains.kdq(2), model.gravity / total_mass,
       -s * gains.kpq(2), -s * gains.kdq(2), 0.0;
  // clang-format on
  return a;
}

CubicCoefficients VerticalEstimatorCharacteristicPolynomial(const PositionGains& gains,
                                                            double payload_mass,
                                                            const LinearModelParameters& model,
                                                            EstimatorSign sign) {
  CheckModel(model, payload_mass);
  const double c =
      EstimatorSignValue(sign) * gains.km * model.gravity / (model.quadrotor_mass + payload_mass);
  return {gains.kdq(2), gains.kpq(2) + c * gains.kdq(2), c * gains.kpq(2)};
}

Matrix11d AugmentedClosedLoopMatrix(const PositionGains& gains, double payload_mass,
                                    const LinearModelParameters& model, EstimatorSign sign) {
  const Eigen::Matrix3d z = VerticalEstimatorMatrix(gains, payload_mass, model, sign);
  constexpr int kZ = ClosedLoopState::kPositionError + 2;
  constexpr int kVz = ClosedLoopState::kVelocityError + 2;
  constexpr int kM = ClosedLoopState::kSize;
  Matrix11d a = Matrix11d::Zero();
  a.topLeftCorner<10, 10>() = ClosedLoopMatrix(gains, model.cable_length, model.gravity);
  a(kVz, kM) = z(1, 2);
  a(kM, kZ) = z(2, 0);
  a(kM, kVz) = z(2, 1);
  return a;
}

Matrix10d MassErrorClosedLoopMatrix(const PositionGains& gains_at_estimate, double payload_mass,
                                    double estimated_payload_mass,
                                    const LinearModelParameters& model) {
  const MassError err = ComputeMassError(payload_mass, estimated_payload_mass, model);
  constexpr int kP = ClosedLoopState::kPositionError;
  constexpr int kV = ClosedLoopState::kVelocityError;
  constexpr int kA = ClosedLoopState::kSwingAngle;
  constexpr int kW = ClosedLoopState::kSwingRate;
  Matrix10d a = ClosedLoopMatrix(gains_at_estimate, model.cable_length, model.gravity);
  // The thrust along the (vertical) cable is scaled by (m_q + m̂)/(m_q + m_p) = 1 + δ.
  a(kV + 2, kP + 2) *= 1.0 + err.delta;
  a(kV + 2, kV + 2) *= 1.0 + err.delta;
  // s E γ: x gets −s β, y gets +s α (E = [e2 e3]).
  a(kV + 0, kA + 1) += -err.s;
  a(kV + 1, kA + 0) += err.s;
  // Swing stiffness a/L instead of g/L.
  for (int i = 0; i < 2; ++i) {
    a(kW + i, kA + i) = -gains_at_estimate.kpl(i) - err.a / model.cable_length;
  }
  return a;
}

Eigen::Matrix4d MassErrorSwingBlock(const SwingBlockGains& gains, double sign, double payload_mass,
                                    double estimated_payload_mass,
                                    const LinearModelParameters& model) {
  const MassError err = ComputeMassError(payload_mass, estimated_payload_mass, model);
  return SwingBlock(gains, sign, model.cable_length, err.a / model.cable_length, err.s);
}

QuarticCoefficients MassErrorSwingCharacteristicPolynomial(const SwingBlockGains& gains,
                                                           double payload_mass,
                                                           double estimated_payload_mass,
                                                           const LinearModelParameters& model) {
  const MassError err = ComputeMassError(payload_mass, estimated_payload_mass, model);
  return SwingBlockCharacteristicPolynomial(gains, model.cable_length, err.a / model.cable_length,
                                            err.s);
}

double MassErrorVerticalOffset(const PositionGains& gains_at_estimate, double payload_mass,
                               double estimated_payload_mass, const LinearModelParameters& model) {
  ComputeMassError(payload_mass, estimated_payload_mass, model);
  // (1 + δ)(g + u*) = g with u* = −k_pz e_z*.
  return model.gravity * (estimated_payload_mass - payload_mass) /
         ((model.quadrotor_mass + estimated_payload_mass) * gains_at_estimate.kpq(2));
}

std::vector<MassErrorPoint> MassErrorSweep(const GainSchedule& schedule, double payload_mass,
                                           const std::vector<double>& estimates,
                                           const LinearModelParameters& model) {
  const double reference = SpectralAbscissa(
      ClosedLoopMatrix(schedule.Evaluate(payload_mass), model.cable_length, model.gravity));
  std::vector<MassErrorPoint> out;
  out.reserve(estimates.size());
  for (double estimate : estimates) {
    const PositionGains gains = schedule.Evaluate(estimate);
    const Matrix10d a = MassErrorClosedLoopMatrix(gains, payload_mass, estimate, model);
    MassErrorPoint p;
    p.estimate = estimate;
    p.eigenvalues = a.eigenvalues();
    p.spectral_abscissa = p.eigenvalues.real().maxCoeff();
    p.abscissa_shift = p.spectral_abscissa - reference;
    p.swing_stiffness = ComputeMassError(payload_mass, estimate, model).a / model.cable_length;
    p.vertical_offset = MassErrorVerticalOffset(gains, payload_mass, estimate, model);
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace slung
