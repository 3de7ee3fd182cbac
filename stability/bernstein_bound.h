#pragma once

#include <vector>

#include "stability/interval.h"
#include "stability/interval_polynomial.h"

namespace slung {

/// A proven enclosure of min_{s ∈ [0,1]} p(s) for an IntervalPolynomial p.
struct PolynomialMinimum {
  /// minimum.lo ≤ min p ≤ minimum.hi, for every polynomial the interval coefficients allow.
  Interval minimum;
  double argmin = 0.0;  ///< an s at which p(s) ≤ minimum.hi is proven
  int boxes = 0;        ///< sub-intervals examined
  bool Positive() const { return minimum.lo > 0.0; }  ///< p > 0 on all of [0, 1], proven
  bool Fails() const { return minimum.hi <= 0.0; }    ///< p(argmin) ≤ 0, proven
};

/// Branch and bound with the Bernstein enclosure: on a sub-interval the polynomial lies between
/// the smallest and largest of its Bernstein coefficients there (range enclosing property), and
/// the end coefficients are its values at the ends. The box with the lowest bound is halved (de
/// Casteljau, in Interval arithmetic) until the best value found is within
/// max(`relative_tolerance`·|value|, 1e-13·scale) of that bound, or `max_boxes` have been
/// examined (then the enclosure is simply wider). Throws std::invalid_argument for degree > 60.
PolynomialMinimum BoundMinimum(const IntervalPolynomial& p, double relative_tolerance = 1e-9,
                               int max_boxes = 20000);

/// A sub-interval [lo, hi] ⊂ [0, 1] of s outside of which no point was left undecided.
struct NonPositiveBand {
  double lo = 0.0;
  double hi = 0.0;
  /// Some point of the band has p ≤ 0 proven (otherwise the band only brackets a place the
  /// subdivision could not decide to the resolution, e.g. a double root at 0).
  bool proven = false;
};

/// The places where p may be ≤ 0: [0, 1] is halved (de Casteljau) and a piece is dropped as soon
/// as all its Bernstein coefficients are > 0 (p > 0 there, proven). The pieces left, of width ≤
/// `resolution` or with p ≤ 0 proven on all of them, are merged into bands. p > 0 is proven on
/// the complement of the bands. At most `max_pieces` pieces are kept; beyond that the remainder
/// is one band.
std::vector<NonPositiveBand> NonPositiveBands(const IntervalPolynomial& p, double resolution,
                                              int max_pieces = 100000);

}  // namespace slung
