#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <optional>
#include <string>

#include "systems/framework/leaf_system.h"

namespace slung {

/// Standard deviations (one per group, every axis alike) and sample rate of a StateSensor.
struct StateSensorParameters {
  double sample_period = 0.01;        ///< h, s
  double position_std = 0.0;          ///< m, per axis
  double velocity_std = 0.0;          ///< m/s, per axis
  double attitude_std = 0.0;          ///< rad, per component of the body-frame error rotation
  double angular_velocity_std = 0.0;  ///< rad/s, per body axis
  double swing_angle_std = 0.0;       ///< rad, on α and β each
  double swing_rate_std = 0.0;        ///< rad/s, on α̇ and β̇ each
  uint64_t seed = 1;

  /// Throws std::invalid_argument naming the field unless h > 0 and every std is ≥ 0, finite.
  void Validate() const;
};

/// A sampled, noisy measurement of the whole plant state (SlungLoadState layout).
///
/// At t_k = k h it reads the true state x(t_k) and holds
///   p̃ = p + σ_p ν_p,  ṽ = v + σ_v ν_v,  q̃ = q ⊗ Exp(σ_R ν_R) (a body-frame error rotation
///   by the rotation vector σ_R ν_R),  Ω̃ = Ω + σ_Ω ν_Ω,
///   (α̃, β̃) = (α, β) + σ_γ ν_γ,  (α̃̇, β̃̇) = (α̇, β̇) + σ_γ̇ ν_γ̇,
/// with ñ, ñ̇ rebuilt from the noisy swing by the paper's eq. 2, n = [sβ, −cβ sα, −cβ cα], and
/// ṅ = −cβ α̇ p2 − β̇ p3, so ñ is a unit vector and ñ·ñ̇ = 0. The ν are standard normal samples
/// CounterNormal(seed, 100 + i, k), i = 0…15 in state order (systems/math/counter_random.h),
/// so noise is reproducible and independent of threads. A group whose σ is 0 is copied
/// untouched: with every σ = 0 the sensor is exactly a sample-and-hold.
///
/// Input "state" (19); output "measured_state" (19, held between samples, not direct
/// feedthrough). Discrete state: the held measurement and the next sample index. Before the
/// first sample (t = 0 in a simulation) the output is `initial_value`.
class StateSensor final : public LeafSystem {
 public:
  /// `initial_value` defaults to hover at the origin (payload straight below, at rest).
  explicit StateSensor(const StateSensorParameters& parameters,
                       const std::optional<Eigen::VectorXd>& initial_value = {},
                       std::string name = "state_sensor");

  const InputPort& state_input() const { return get_input_port(0); }
  const OutputPort& measured_state_output() const { return get_output_port(0); }
  const StateSensorParameters& parameters() const { return parameters_; }

 private:
  void Sample(const Context& context, Eigen::VectorXd* next) const;
  void CalcMeasuredState(const Context& context, Eigen::VectorXd* value) const;

  StateSensorParameters parameters_;
};

}  // namespace slung
