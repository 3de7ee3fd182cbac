#pragma once

#include <Eigen/Dense>
#include <string>

#include "systems/framework/leaf_system.h"

namespace slung {

/// Parameters of DragDisturbance (the paper's values, Sec. IV).
struct DragParameters {
  double linear = 0.172;      // μ1, N·s/m
  double quadratic = 0.0025;  // μ2, N·s²/m²
  /// Adds input "wind" (3, m/s): drag acts on the velocity relative to the air, v − w.
  bool wind_input = false;
  /// Acts on the payload: reads input "payload" (6: p_l m, v_l m/s, the plant's "payload"
  /// output) instead of "state", for the plant's "force_payload".
  bool on_payload = false;
};

/// Aerodynamic drag on the quadrotor, linear plus quadratic in airspeed (our reading of eq. 94):
///   F_e = −(μ1 |v| + μ2 |v|²) v/|v| = −μ1 v − μ2 |v| v,   v = ṗ_q (− wind),
/// which is zero and C¹ at v = 0. The printed (94) squares ‖p̈_q‖ instead of ‖ṗ_q‖: a force
/// depending on the acceleration it causes is an algebraic loop, not a drag law
/// (docs/paper-errata.md).
///
/// Input "state" (19, SlungLoadState: uses v_q) — or "payload" (6, uses v_l) with
/// `on_payload` — optionally "wind" (3). Output "force" (3, N, inertial; direct feedthrough),
/// for the plant's "force_quadrotor" (or "force_payload").
class DragDisturbance final : public LeafSystem {
 public:
  explicit DragDisturbance(const DragParameters& parameters = {}, std::string name = "drag");

  /// The drag law (allocation-free) at air-relative velocity `v`.
  static Eigen::Vector3d Force(const DragParameters& parameters, const Eigen::Vector3d& v);

  const DragParameters& parameters() const { return parameters_; }

 private:
  void CalcForce(const Context& context, Eigen::VectorXd* force) const;

  DragParameters parameters_;
  int state_port_ = -1;
  int velocity_offset_ = 0;
  int wind_port_ = -1;
};

}  // namespace slung
