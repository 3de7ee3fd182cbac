#pragma once

#include <Eigen/Dense>
#include <string>

#include "systems/framework/leaf_system.h"

namespace slung {

/// Geometry and limits of a four-rotor vehicle.
struct RotorConfiguration {
  enum class Frame { kX, kPlus };
  Frame frame = Frame::kX;
  double arm_length = 0.17;        // m, centre to rotor
  double yaw_coefficient = 0.016;  // m: reaction torque per unit thrust, τ_z,i = ±c t_i
  double min_thrust = 0.0;         // N per rotor
  double max_thrust = 6.0;         // N per rotor
  double time_constant = 0.0;      // s, first-order motor lag; 0: instantaneous
  /// Each rotor's thrust at t = 0 when lagged (the lag's initial state), N; within the limits.
  double initial_thrust = 0.0;

  /// Throws std::invalid_argument naming the field for non-positive or inconsistent values.
  void Validate() const;
};

/// Turns a commanded total thrust and body torque into four rotor thrusts, limits each to
/// [min_thrust, max_thrust], optionally lags them (first order), and outputs what the rotors
/// actually produce.
///
/// Rotor i sits at (x_i, y_i) in the body frame and spins with sign s_i (alternating), so
/// [f; τ_x; τ_y; τ_z] = M t with M's columns (1, y_i, −x_i, s_i c). The commanded rotor thrusts
/// are t = M⁻¹ [f; τ] (exact inside the limits), clipped to the limits.
///
/// Inputs "thrust"(1, N) and "torque"(3, N·m). Outputs "thrust"(1) and "torque"(3) actually
/// produced, "rotor_thrusts"(4, N), and "saturated"(1: 1 when a rotor command is clipped, else
/// 0) so controllers can stop integrating (e.g. the mass estimator's freeze input). With a lag
/// the rotor thrusts are continuous state and the outputs are not direct feedthrough; without
/// one they are.
class RotorMixer final : public LeafSystem {
 public:
  explicit RotorMixer(const RotorConfiguration& configuration, std::string name = "rotors");

  const RotorConfiguration& configuration() const { return configuration_; }
  /// M: rotor thrusts to (f, τ).
  const Eigen::Matrix4d& mixing_matrix() const { return mixing_; }
  /// The clipped rotor commands for a wrench (f, τ); `saturated` reports clipping.
  Eigen::Vector4d RotorCommands(double thrust, const Eigen::Vector3d& torque,
                                bool* saturated) const;

 private:
  void DoCalcTimeDerivatives(const Context& context,
                             Eigen::Ref<Eigen::VectorXd> derivatives) const override;
  Eigen::Vector4d RotorThrusts(const Context& context) const;
  void CalcThrust(const Context& context, Eigen::VectorXd* out) const;
  void CalcTorque(const Context& context, Eigen::VectorXd* out) const;
  void CalcRotorThrusts(const Context& context, Eigen::VectorXd* out) const;
  void CalcSaturated(const Context& context, Eigen::VectorXd* out) const;

  RotorConfiguration configuration_;
  Eigen::Matrix4d mixing_;
  Eigen::Matrix4d unmixing_;
  bool lagged_;
};

}  // namespace slung
