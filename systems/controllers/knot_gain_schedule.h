#pragma once

#include <memory>
#include <string>
#include <vector>

#include "systems/controllers/gain_schedule.h"

namespace slung {

/// The gains at one payload mass of a KnotGainSchedule.
struct GainKnot {
  double mass = 0.0;  // kg
  PositionGains gains;
};

/// Gains tabulated at payload-mass knots and interpolated per gain component; constant
/// extrapolation (the end knots' gains) outside [first knot, last knot].
///
/// kPiecewiseLinear joins the knots by straight lines (so it reproduces any affine schedule,
/// such as Table 2's, exactly). kMonotoneCubic is the shape-preserving piecewise cubic Hermite
/// interpolant (Fritsch–Carlson conditions with Fritsch–Butland harmonic-mean slopes, as in
/// PCHIP): C¹, through every knot, and monotone on each interval where the data are, so no gain
/// overshoots its neighbouring knots (a sign change of a gain would break the Hurwitz
/// conditions the knots were designed for).
class KnotGainSchedule final : public GainSchedule {
 public:
  enum class Interpolation { kPiecewiseLinear, kMonotoneCubic };

  /// Throws std::invalid_argument unless there is at least one knot, the masses are finite and
  /// strictly increasing, and every gain is finite.
  KnotGainSchedule(std::vector<GainKnot> knots, Interpolation interpolation);

  /// Samples `schedule` at `masses` (strictly increasing).
  static KnotGainSchedule Sample(const GainSchedule& schedule, const std::vector<double>& masses,
                                 Interpolation interpolation);

  PositionGains Evaluate(double payload_mass) const override;
  std::unique_ptr<GainSchedule> Clone() const override;
  std::string description() const override;

  const std::vector<GainKnot>& knots() const { return knots_; }
  Interpolation interpolation() const { return interpolation_; }
  /// dK/dm at each knot (ToVector order, 1/kg per gain unit) used by the monotone cubic
  /// Hermite pieces; zero for kPiecewiseLinear. Lets an analysis rebuild each piece exactly.
  const std::vector<PositionGainVector>& slopes() const { return slopes_; }

 private:
  std::vector<GainKnot> knots_;
  Interpolation interpolation_;
  std::vector<double> masses_;
  std::vector<PositionGainVector> values_;
  std::vector<PositionGainVector> slopes_;  // dK/dm at the knots (monotone cubic only)
};

}  // namespace slung
