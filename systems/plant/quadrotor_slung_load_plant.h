#pragma once

#include <Eigen/Dense>
#include <optional>
#include <string>

#include "systems/framework/leaf_system.h"
#include "systems/plant/slung_load_dynamics.h"
#include "systems/plant/slung_load_parameters.h"
#include "systems/plant/slung_load_state.h"

namespace slung {

/// Quadrotor with a cable-suspended point-mass payload on a cable that is taut (paper eqs.
/// 1–15) or slack (docs/model.md, "Slack cable").
///
/// Continuous state: the 19 entries of SlungLoadState, the cable slots holding
/// s = (p_l − p_q)/L and ṡ (HybridCable). Discrete state: [mode (CableMode), number of impacts,
/// energy the impacts dissipated (J)]. Dynamics: SlungLoadDynamics when taut (Newton–Euler with
/// the rigid-cable constraint), HybridCable::EvaluateSlack when slack. Witness functions:
/// "cable slackens" (taut, the tension falls through zero) and "cable tightens" (slack, |s|
/// reaches 1 with the bodies separating: the impact of HybridCable::ApplyImpact; with e = 0, or
/// a rebound slower than 1 mm/s, the cable is taut afterwards if it then carries tension).
///
/// Inputs:  "thrust" (1, N, along body z), "torque" (3, N·m, body frame),
///          "force_quadrotor" (3, N, inertial), "force_payload" (3, N, inertial).
/// Outputs: "state" (19, SlungLoadState layout, n and quaternion normalised, ṅ tangent),
///          "swing" (4: α, β rad, α̇, β̇ rad/s), "payload" (6: p_l m, v_l m/s) — these three
///          do not depend on the inputs; "acceleration" (3: p̈_q, m/s²) and "tension" (1, N,
///          0 when slack) are direct feedthrough; "mode" (1: CableMode) is not. While slack,
///          "state" and "swing" show the direction of the payload, n = s/|s|.
///
/// The physical parameters are the context's numeric parameters, so the payload mass can be
/// changed per context (pick-up, release, Monte-Carlo). CheckInvariants reports a
/// non-finite state, a negative tension in taut mode (a missed "cable slackens" event) and a
/// slack payload beyond the cable's length.
class QuadrotorSlungLoadPlant final : public LeafSystem {
 public:
  /// Index of each physical parameter in the context's numeric parameter vector.
  enum ParameterIndex {
    kQuadrotorMass = 0,
    kPayloadMass,
    kCableLength,
    kGravity,
    kInertiaX,
    kInertiaY,
    kInertiaZ,
    kCableRestitution,
    kGroundHeight,
    kNumParameters
  };
  /// What the cable and the payload are doing (the "mode" output): in the air on a taut or a
  /// slack cable, or resting on the ground with the cable slack or taut (tension below the
  /// payload's weight).
  enum class CableMode { kTaut = 0, kSlack = 1, kOnGroundSlack = 2, kOnGroundTaut = 3 };
  /// Index of each entry of the discrete state: kMode is the cable (0 taut, 1 slack),
  /// kGrounded 1 while the payload rests on the ground.
  enum DiscreteIndex { kMode = 0, kImpacts, kDissipatedEnergy, kGrounded, kNumDiscreteStates };

  /// Throws std::invalid_argument for invalid parameters or an invalid initial state (wrong
  /// size, non-finite, zero cable direction or quaternion). Default initial state: hovering at
  /// the origin with the payload straight below, at rest. With `payload_on_ground` the payload
  /// starts resting on the ground (parameters.ground_height finite): the cable slots hold s with
  /// |s| <= 1 and the payload at the ground's height (MakeGroundState), slack unless |s| = 1.
  explicit QuadrotorSlungLoadPlant(const SlungLoadParameters& parameters = {},
                                   const std::optional<Eigen::VectorXd>& initial_state = {},
                                   std::string name = "plant", bool payload_on_ground = false);

  const InputPort& thrust_input() const { return get_input_port(0); }
  const InputPort& torque_input() const { return get_input_port(1); }
  const InputPort& force_quadrotor_input() const { return get_input_port(2); }
  const InputPort& force_payload_input() const { return get_input_port(3); }
  const OutputPort& state_output() const { return get_output_port(0); }
  const OutputPort& swing_output() const { return get_output_port(1); }
  const OutputPort& payload_output() const { return get_output_port(2); }
  const OutputPort& acceleration_output() const { return get_output_port(3); }
  const OutputPort& tension_output() const { return get_output_port(4); }
  const OutputPort& mode_output() const { return get_output_port(5); }
  /// 1 while the cable pulls (taut, in the air or on the ground), 0 while slack: what a load
  /// cell at the hook reads, thresholded. Not direct feedthrough.
  const OutputPort& cable_taut_output() const { return get_output_port(6); }

  CableMode mode(const Context& context) const;
  /// Number of cable impacts (slack → taut snatches) and the energy they dissipated, J.
  int impacts(const Context& context) const;
  double dissipated_energy(const Context& context) const;

  /// The parameters the plant was built with (the contexts' defaults).
  const SlungLoadParameters& default_parameters() const { return default_parameters_; }
  /// The parameters in `context` (this plant's own context).
  SlungLoadParameters GetParameters(const Context& context) const;
  /// Validates and stores `parameters` in `context`.
  void SetParameters(Context* context, const SlungLoadParameters& parameters) const;
  double payload_mass(const Context& context) const;
  /// Throws std::invalid_argument unless `mass` is positive and finite.
  void SetPayloadMass(Context* context, double mass) const;

  /// A state at quadrotor position `position` (at rest) with swing angles α, β and rates,
  /// attitude `quaternion_wxyz` (identity by default), zero body rates.
  static Eigen::VectorXd MakeState(const Eigen::Vector3d& position, double alpha = 0.0,
                                   double beta = 0.0, double alpha_dot = 0.0, double beta_dot = 0.0,
                                   const Eigen::Vector4d& quaternion_wxyz = Eigen::Vector4d(1, 0, 0,
                                                                                            0));
  /// The general form: position, velocity, (α, β, α̇, β̇), attitude, body rates.
  static Eigen::VectorXd MakeState(const Eigen::Vector3d& position, const Eigen::Vector3d& velocity,
                                   const SlungLoadDynamics::SwingVector& swing,
                                   const Eigen::Vector4d& quaternion_wxyz,
                                   const Eigen::Vector3d& angular_velocity);
  /// A state with the vehicle at `position`, velocity `velocity` (level, at rest in rotation)
  /// and the payload resting on the ground at `ground_height` straight below it. Throws
  /// std::invalid_argument unless 0 < position.z − ground_height <= cable_length.
  static Eigen::VectorXd MakeGroundState(const Eigen::Vector3d& position,
                                         const Eigen::Vector3d& velocity, double cable_length,
                                         double ground_height);

 private:
  // The "dynamics" cache entry: the equations of motion at `context` with zero torque, packed
  // (dx/dt, p̈_q, p̈_l, T). The torque only turns the vehicle (Ω̇), so the derivative takes it
  // from here and adds Ω̇, and the tension and acceleration outputs, which the monitor, the
  // invariant check and the slackening guard sample at every step and log instant, never
  // evaluate the attitude controller.
  void CalcDynamics(const Context& context, Eigen::VectorXd* packed) const;

  void DoCalcTimeDerivatives(const Context& context,
                             Eigen::Ref<Eigen::VectorXd> derivatives) const override;
  std::string DoCheckInvariants(const Context& context) const override;

  void CalcState(const Context& context, Eigen::VectorXd* value) const;
  void CalcSwing(const Context& context, Eigen::VectorXd* value) const;
  void CalcPayload(const Context& context, Eigen::VectorXd* value) const;
  void CalcAcceleration(const Context& context, Eigen::VectorXd* value) const;
  void CalcTension(const Context& context, Eigen::VectorXd* value) const;
  void CalcMode(const Context& context, Eigen::VectorXd* value) const;
  void CalcCableTaut(const Context& context, Eigen::VectorXd* value) const;

  // Witness guards (dimensionless) and handlers.
  // The modes each witness can fire from (DeclareWitnessFunction's `armed`).
  bool CanSlacken(const Context& context) const;
  bool CanTighten(const Context& context) const;
  bool CanLand(const Context& context) const;
  bool CanLiftOff(const Context& context) const;
  double SlackeningGuard(const Context& context) const;
  double TighteningGuard(const Context& context) const;
  double LandingGuard(const Context& context) const;
  double LiftOffGuard(const Context& context) const;
  void Slacken(Context* context) const;
  void Tighten(Context* context) const;
  void Land(Context* context) const;
  void LiftOff(Context* context) const;
  // Whether the tension the taut equations give is below the slack level (−1e-9 m_p g): a
  // cable that does not pull even so much cannot be taut.
  bool IsBelowSlackLevel(const Context& context) const;
  // After a change of the cable's mode on the ground: taut only if the tether then pulls.
  void SettleOnGround(Context* context) const;
  static bool IsSlack(const Context& context) { return context.get_discrete_state()[kMode] != 0.0; }
  static bool IsGrounded(const Context& context) {
    return context.get_discrete_state()[kGrounded] != 0.0;
  }

  SlungLoadParameters default_parameters_;
  const CacheEntry* dynamics_ = nullptr;
};

}  // namespace slung
