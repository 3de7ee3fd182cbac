#include "systems/controllers/geometric_attitude_controller.h"

#include <cmath>
#include <stdexcept>

#include "systems/math/so3.h"
#include "systems/plant/slung_load_state.h"

namespace slung {

AttitudeGains AttitudeGains::FromBandwidth(const Eigen::Vector3d& inertia_diagonal,
                                           double natural_frequency, double damping_ratio) {
  if (!(inertia_diagonal.minCoeff() > 0.0) || !(natural_frequency > 0.0) ||
      !(damping_ratio > 0.0)) {
    throw std::invalid_argument("AttitudeGains::FromBandwidth: J, ω_n and ζ must be positive");
  }
  AttitudeGains g;
  const double kr = inertia_diagonal.x() * natural_frequency * natural_frequency;
  g.kr.setConstant(kr);
  for (int i = 0; i < 3; ++i)
    g.komega(i) = 2.0 * damping_ratio * std::sqrt(kr * inertia_diagonal(i));
  return g;
}

GeometricAttitudeController::GeometricAttitudeController(
    const GeometricAttitudeControllerOptions& options, std::string name)
    : LeafSystem(std::move(name)),
      gains_(options.use_default_gains ? AttitudeGains::FromBandwidth(options.inertia_diagonal)
                                       : options.gains),
      inertia_(options.inertia_diagonal) {
  if (!(inertia_.minCoeff() > 0.0) || !inertia_.allFinite()) {
    throw std::invalid_argument("GeometricAttitudeController: inertia must be positive");
  }
  if (!(gains_.kr.minCoeff() >= 0.0) || !(gains_.komega.minCoeff() >= 0.0) ||
      !gains_.kr.allFinite() || !gains_.komega.allFinite()) {
    throw std::invalid_argument("GeometricAttitudeController: gains must be finite and >= 0");
  }
  state_port_ = DeclareVectorInputPort("state", SlungLoadState::kSize).index();
  attitude_port_ = DeclareVectorInputPort("desired_attitude", 9).index();
  if (options.desired_rates_input) {
    rates_port_ = DeclareVectorInputPort("desired_rates", 6).index();
  }
  DeclareVectorOutputPort("torque", 3, &GeometricAttitudeController::CalcTorque,
                          DirectFeedthrough::kYes);
}

Eigen::Vector3d GeometricAttitudeController::ComputeTorque(
    const AttitudeGains& gains, const Eigen::Vector3d& inertia_diagonal, const Eigen::Matrix3d& r,
    const Eigen::Vector3d& omega, const Eigen::Matrix3d& rd, const Eigen::Vector3d& omega_d,
    const Eigen::Vector3d& omega_d_dot) {
  const Eigen::Matrix3d re = r.transpose() * rd;
  const Eigen::Vector3d e_r = LogSO3(re);
  const Eigen::Vector3d omega_d_body = re * omega_d;  // Ω_d expressed in the current body frame
  const Eigen::Vector3d e_omega = omega_d_body - omega;
  const Eigen::Vector3d j_omega = inertia_diagonal.cwiseProduct(omega);
  const Eigen::Vector3d feedforward =
      inertia_diagonal.cwiseProduct(re * omega_d_dot - omega.cross(omega_d_body));
  return gains.kr.cwiseProduct(e_r) + gains.komega.cwiseProduct(e_omega) + omega.cross(j_omega) +
         feedforward;
}

void GeometricAttitudeController::CalcTorque(const Context& context,
                                             Eigen::VectorXd* torque) const {
  const Eigen::VectorXd& x = get_input_port(state_port_).Eval(context);
  const Eigen::VectorXd& rd_in = get_input_port(attitude_port_).Eval(context);
  const Eigen::Vector4d q = x.segment<4>(SlungLoadState::kQuaternion);
  const Eigen::Vector3d omega = x.segment<3>(SlungLoadState::kAngularVelocity);
  const Eigen::Matrix3d rd = Eigen::Map<const Eigen::Matrix3d>(rd_in.data());
  Eigen::Vector3d omega_d = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_d_dot = Eigen::Vector3d::Zero();
  if (rates_port_ >= 0) {
    const Eigen::VectorXd& rates = get_input_port(rates_port_).Eval(context);
    omega_d = rates.head<3>();
    omega_d_dot = rates.tail<3>();
  }
  *torque =
      ComputeTorque(gains_, inertia_, QuaternionToRotation(q), omega, rd, omega_d, omega_d_dot);
}

}  // namespace slung
