#pragma once

#include <cstdint>

namespace slung {

/// Counter-based pseudo-random numbers: sample k of channel c for seed s is a pure function of
/// (s, c, k), so a simulation draws the same noise whatever the order of evaluation, the number
/// of threads or where a run is resumed. The generator is splitmix64 (Steele, Lea, Flood 2014)
/// applied to a key mixed from the three integers.
///
/// Channel map (channels of one seed must not be shared by two noise sources):
///   0–2     WindModel: Dryden white noise for u, v, w (systems/disturbances/wind_model.h)
///   3–99    reserved for disturbances
///   100–115 StateSensor: position x, y, z (100–102), velocity (103–105), attitude rotation
///           vector (106–108), body rates (109–111), swing angles α, β (112, 113), swing rates
///           α̇, β̇ (114, 115) (systems/sensors/state_sensor.h)
///   116–    free
struct CounterRandomChannel {
  static constexpr int kWindFirst = 0;
  static constexpr int kStateSensorFirst = 100;
  static constexpr int kStateSensorCount = 16;
};

/// One round of splitmix64's output function on `x` (a bijection of 64-bit integers).
uint64_t SplitMix64(uint64_t x);

/// Uniform in (0, 1), never 0 or 1: the top 53 bits of the key's hash, centred in their cell.
double CounterUniform(uint64_t seed, int channel, uint64_t k);

/// Standard normal sample k of `channel` for `seed` (Box–Muller on two splitmix64 outputs).
double CounterNormal(uint64_t seed, int channel, uint64_t k);

}  // namespace slung
