#pragma once

#include <string>
#include <vector>

#include "systems/framework/leaf_system.h"

namespace slung {

/// An impulse sequence Σ A_i δ(t − t_i) (times in s, ascending, first at 0).
struct ShaperImpulses {
  std::vector<double> amplitudes;
  std::vector<double> times;
};

/// Zero-vibration shaper for a mode of natural frequency `omega` (rad/s) and damping ratio
/// `zeta` ∈ [0, 1): with K = exp(−ζπ/√(1−ζ²)) and damped period T_d = 2π/(ω√(1−ζ²)),
/// A = [1, K]/(1 + K), t = [0, T_d/2]. Throws std::invalid_argument for bad ω or ζ.
ShaperImpulses DesignZvShaper(double omega, double zeta);

/// Zero-vibration-and-derivative shaper: A = [1, 2K, K²]/(1 + K)², t = [0, T_d/2, T_d].
/// Its residual vibration also has zero slope in ω at the design point.
ShaperImpulses DesignZvdShaper(double omega, double zeta);

/// ZVDD (second derivative also zero): A = [1, 3K, 3K², K³]/(1 + K)³, t = [0, T_d/2, T_d,
/// 3T_d/2]; for when ZVD's ±14 % (5 %-residual) frequency insensitivity is not enough.
ShaperImpulses DesignZvddShaper(double omega, double zeta);

/// Residual vibration of a mode (ω, ζ) driven by the impulses, relative to one unit impulse:
/// V = e^{−ζω t_n} √((Σ A_i e^{ζω t_i} cos ω_d t_i)² + (Σ A_i e^{ζω t_i} sin ω_d t_i)²),
/// ω_d = ω√(1−ζ²), t_n the last impulse time. V = 1 for no shaping, 0 for perfect cancellation.
double ResidualVibration(const ShaperImpulses& impulses, double omega, double zeta);

/// The largest period h ≤ `max_period` such that every impulse time is a whole multiple of h,
/// so the shaper's sampling events (and the integrator restarts they cause) fall on the
/// instants where a shaped step jumps. Falls back to `max_period` if the times have no common
/// divisor of that size.
double SuggestShaperSamplePeriod(const ShaperImpulses& impulses, double max_period);

/// Input shaper: convolves its vector input with an impulse train, y(t) = Σ A_i ũ(t − t_i).
///
/// The delays t_i are applied exactly (no Padé or other rational approximation of e^{−s t_i}):
/// ũ is the input reconstructed from a history sampled every `sample_period` h from
/// `start_time` (periodic discrete update into a ring buffer in the discrete state), linearly
/// interpolated between samples and, between the last sample and now, towards the current input
/// value. ũ is therefore exact for inputs that are piecewise linear with breakpoints on the
/// sample grid (constants, steps at t_start, ramps) and O(h²) accurate for smooth inputs; a
/// jump between sample instants is smeared over one sample interval. Before `start_time` the
/// input is taken to be `initial_input` (the system starts at rest at its initial reference);
/// with no initial_input, the input's value at start_time is used, i.e. no step at the start.
///
/// Ports: input "u" (size n), output "y" (size n, same units as u). "y" is direct feedthrough
/// iff some t_i < h (typically t_0 = 0, so it is: the shaped reference normally comes from a
/// trajectory source, which creates no algebraic loop).
class InputShaper final : public LeafSystem {
 public:
  InputShaper(int size, ShaperImpulses impulses, double sample_period,
              const Eigen::VectorXd& initial_input = Eigen::VectorXd(), double start_time = 0.0,
              std::string name = "input_shaper");

  const ShaperImpulses& impulses() const { return impulses_; }
  double sample_period() const { return period_; }
  double start_time() const { return start_time_; }
  /// Number of input samples kept (enough to cover the longest delay plus one interval).
  int history_length() const { return history_; }

  /// Sets the value the input is taken to have before start_time in `context` (e.g. a run's
  /// initial position), replacing the constructor's initial_input.
  void SetInitialInput(Context* context, const Eigen::Ref<const Eigen::VectorXd>& value) const;

 private:
  // Discrete state: [sample count, use-first-sample flag, initial input (n), ring of
  // history_ rows (t, u(n))].
  static constexpr int kCount = 0;
  static constexpr int kUseFirstSample = 1;
  static constexpr int kInitialInput = 2;
  int RowOffset(long sample) const {
    return kInitialInput + size_ + static_cast<int>(sample % history_) * (size_ + 1);
  }

  void Sample(const Context& context, Eigen::VectorXd* next) const;
  void CalcOutput(const Context& context, Eigen::VectorXd* y) const;
  // Adds weight·ũ(s) to *y.
  void AddDelayedInput(const Context& context, double s, double weight, Eigen::VectorXd* y) const;

  int size_;
  ShaperImpulses impulses_;
  double period_;
  double start_time_;
  int history_;
  bool feedthrough_;
};

}  // namespace slung
