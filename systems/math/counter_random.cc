#include "systems/math/counter_random.h"

#include <cmath>
#include <numbers>

namespace slung {
namespace {

// The key of sample pair k of a channel; Box–Muller uses key and key + 1, hence the 2 k.
uint64_t Key(uint64_t seed, int channel, uint64_t k) {
  return SplitMix64(seed ^ SplitMix64(static_cast<uint64_t>(channel) + 1)) + 2 * k;
}

double UnitInterval(uint64_t bits) { return (static_cast<double>(bits >> 11) + 0.5) * 0x1.0p-53; }

}  // namespace

uint64_t SplitMix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

double CounterUniform(uint64_t seed, int channel, uint64_t k) {
  return UnitInterval(SplitMix64(Key(seed, channel, k)));
}

double CounterNormal(uint64_t seed, int channel, uint64_t k) {
  const uint64_t key = Key(seed, channel, k);
  const double u1 = UnitInterval(SplitMix64(key));
  const double u2 = UnitInterval(SplitMix64(key + 1));
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace slung
