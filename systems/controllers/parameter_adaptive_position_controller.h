#pragma once

#include <string>

#include "systems/controllers/parameter_adaptive_control_law.h"
#include "systems/framework/leaf_system.h"

namespace slung {

/// The paper's position and swing controller (eq. 50–52, 67–68) as a block; the law itself is
/// ParameterAdaptiveControlLaw.
///
/// Inputs: "state" (19, SlungLoadState), "reference" (9: p_d, ṗ_d, p̈_d), "mass_estimate"
/// (1, m̂, kg). Outputs, all direct feedthrough: "thrust" (1, f, N), "desired_attitude"
/// (9, R_d column-major), "u_q" (3, m/s², for the mass estimator), "force" (3, F_d, N),
/// "u_l" (2, rad/s²), and "packed" (18: f, R_d, u_q, F_d, u_L — the single evaluation of the
/// law that the other outputs slice, so the law runs once per context change).
class ParameterAdaptivePositionController final : public LeafSystem {
 public:
  ParameterAdaptivePositionController(const ControllerModel& model, const GainSchedule& schedule,
                                      std::string name = "position_controller");

  const ParameterAdaptiveControlLaw& law() const { return law_; }

 private:
  // Layout of output "packed": every other output is a slice of this one evaluation.
  static constexpr int kThrust = 0;
  static constexpr int kAttitude = 1;
  static constexpr int kUq = 10;
  static constexpr int kForce = 13;
  static constexpr int kUl = 16;
  static constexpr int kPackedSize = 18;

  void CalcPacked(const Context& context, Eigen::VectorXd* packed) const;
  void CalcThrust(const Context& context, Eigen::VectorXd* out) const;
  void CalcAttitude(const Context& context, Eigen::VectorXd* out) const;
  void CalcUq(const Context& context, Eigen::VectorXd* out) const;
  void CalcForce(const Context& context, Eigen::VectorXd* out) const;
  void CalcUl(const Context& context, Eigen::VectorXd* out) const;
  const Eigen::VectorXd& Packed(const Context& context) const;

  ParameterAdaptiveControlLaw law_;
  int state_port_ = -1;
  int reference_port_ = -1;
  int mass_port_ = -1;
  int packed_port_ = -1;
};

}  // namespace slung
