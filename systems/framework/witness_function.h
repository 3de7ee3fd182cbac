#pragma once

namespace slung {

class LeafSystem;
class Context;

/// Which sign change of a witness guard g(context) is an event (Drake's
/// WitnessFunctionDirection). A guard that is exactly zero when integration (re)starts is not a
/// crossing until it has left zero; the Simulator's initial check is the one exception (see
/// Simulator::Initialize).
enum class WitnessDirection {
  kPositiveThenNonPositive,  ///< g falls from > 0 to <= 0
  kNegativeThenNonNegative,  ///< g rises from < 0 to >= 0
  kCrossesZero,              ///< either
};

/// True if going from `before` to `after` is a crossing in `direction`.
inline bool IsWitnessCrossing(WitnessDirection direction, double before, double after) {
  const bool falling = before > 0.0 && after <= 0.0;
  const bool rising = before < 0.0 && after >= 0.0;
  switch (direction) {
    case WitnessDirection::kPositiveThenNonPositive:
      return falling;
    case WitnessDirection::kNegativeThenNonNegative:
      return rising;
    case WitnessDirection::kCrossesZero:
      return falling || rising;
  }
  return false;
}

/// A witness function of one leaf system, bound to that leaf's context inside a root context.
/// The Simulator collects these once (System::CollectWitnessFunctions).
struct BoundWitness {
  const LeafSystem* system;
  Context* context;  // the leaf's (sub)context
  int index;         // index among the leaf's witness functions
};

}  // namespace slung
