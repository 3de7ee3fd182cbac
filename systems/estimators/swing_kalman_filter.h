#pragma once

#include <Eigen/Dense>
#include <optional>
#include <string>

#include "systems/framework/leaf_system.h"

namespace slung {

/// Model, noise and initial uncertainty of a SwingKalmanFilter, SI units.
struct SwingKalmanFilterParameters {
  double cable_length = 1.0;    ///< L, m
  double gravity = 9.81;        ///< g, m/s²
  double sample_period = 0.01;  ///< h, s: must equal the StateSensor's
  double angle_std = 0.01;      ///< σ_z, rad: std dev of the measured α and β
  /// q, rad²/s³: two-sided spectral density of the white angular-acceleration noise that
  /// stands for everything the linear model leaves out (payload drag, nonlinearity, the error
  /// of holding p̈_q over a sample period).
  double process_noise = 0.01;
  double initial_angle_std = 0.05;  ///< rad, of the initial estimate of α and β
  double initial_rate_std = 0.2;    ///< rad/s, of the initial estimate of α̇ and β̇

  /// Throws std::invalid_argument naming the field unless L, g, h, σ_z, the initial stds are
  /// > 0 and q ≥ 0, all finite.
  void Validate() const;
};

/// Discrete-time Kalman filter of the swing angles on the linearised pendulum, one 2-state
/// filter per axis, in place of a perfect swing measurement.
///
/// Model (docs/measurement.md §2): the payload hangs from the accelerating quadrotor,
/// L n̈_⊥ = −(I − n nᵀ)(p̈_q + g e3); linearised about n = −e3 with n = [sβ, −cβ sα, −cβ cα]
/// (paper eq. 2) this is, per axis γ ∈ {α, β} with x = [γ, γ̇],
///   β̈ = −ω² β − a_x / L,   α̈ = −ω² α + a_y / L,   ω² = (g + a_z) / L,
/// with a = p̈_q the quadrotor's inertial acceleration (input), plus white noise of density q.
/// Over one sample period with a held, exactly: x_{k+1} = Φ x_k + Γ b + w_k, w_k ~ N(0, Q),
///   Φ = [[C, S], [−ω² S, C]],  Γ = [D, S],  Q = q [[E, S²/2], [S²/2, (h + S C)/2]],
/// C = cos ωh, S = sin(ωh)/ω, D = (1 − C)/ω², E = (h − S C)/(2ω²) (hyperbolic when ω² < 0,
/// series when |ω²| h² ≤ 1). Measurement z = γ + v, v ~ N(0, σ_z²) (only the angles).
///
/// Timing: the simulator fires all discrete updates at t_k from the same pre-update context, so
/// at t_{k+1} the input "measured_state" holds the sensor's sample from t_k. The update at
/// t_{k+1} (first at t = h) corrects the stored prediction for t_k with that sample, then
/// predicts to t_{k+1} with the acceleration read at t_{k+1}⁻ (that of the interval just ended),
/// and holds x̂_{k+1|k} and P_{k+1|k} until t_{k+2}. So the swing estimate is as recent as a
/// sample would be; the other 15 entries of "state" are the sample from t_k (one period older).
///
/// Inputs: "measured_state" (19, SlungLoadState layout; α, β are read from its n),
///         "acceleration" (3, p̈_q, m/s², inertial; the plant's "acceleration" output).
/// Outputs (none direct feedthrough, so the feedthrough "acceleration" closes no algebraic
/// loop): "state" (19: the held measurement with n, ṅ rebuilt from α̂, β̂, α̂̇, β̂̇),
///         "swing" (4: α̂, β̂ rad, α̂̇, β̂̇ rad/s), "swing_std" (4: √ of the matching diagonal
///         entries of P). Before t = h they hold `initial_state` and the initial covariance.
class SwingKalmanFilter final : public LeafSystem {
 public:
  /// One axis' exact discretisation (see the class comment): x⁺ = Φ x + Γ b + w, cov w = Q.
  struct Discretization {
    Eigen::Matrix2d phi;
    Eigen::Vector2d gamma;
    Eigen::Matrix2d q;
  };

  /// `initial_state` (19, SlungLoadState layout) is the output until the first update, and
  /// its swing is the initial estimate; default: hover at the origin, payload straight below.
  explicit SwingKalmanFilter(const SwingKalmanFilterParameters& parameters,
                             const std::optional<Eigen::VectorXd>& initial_state = {},
                             std::string name = "swing_filter");

  const InputPort& measured_state_input() const { return get_input_port(0); }
  const InputPort& acceleration_input() const { return get_input_port(1); }
  const OutputPort& state_output() const { return get_output_port(0); }
  const OutputPort& swing_output() const { return get_output_port(1); }
  const OutputPort& swing_std_output() const { return get_output_port(2); }
  const SwingKalmanFilterParameters& parameters() const { return parameters_; }

  /// Φ, Γ (per unit of b) and Q for ω² = `omega_sq` (1/s², any sign), period h > 0 and noise
  /// density q ≥ 0. Allocation-free.
  static Discretization Discretize(double omega_sq, double h, double q);

  /// The 2×2 covariance of axis `axis` (0: α, 1: β) held in `context`.
  Eigen::Matrix2d Covariance(const Context& context, int axis) const;

 private:
  void Update(const Context& context, Eigen::VectorXd* next) const;
  void CalcState(const Context& context, Eigen::VectorXd* value) const;
  void CalcSwing(const Context& context, Eigen::VectorXd* value) const;
  void CalcSwingStd(const Context& context, Eigen::VectorXd* value) const;
  std::string DoCheckInvariants(const Context& context) const override;

  SwingKalmanFilterParameters parameters_;
};

}  // namespace slung
