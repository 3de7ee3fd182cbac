// libFuzzer entry point for one target of fuzz_targets.h, chosen at compile time
// (-DSLUNG_FUZZ_TARGET="scenario"); built by `make fuzz` with clang.
#include <cstddef>
#include <cstdint>

#include "tests/fuzz/fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const slung::fuzz::FuzzTarget& target = slung::fuzz::FindFuzzTarget(SLUNG_FUZZ_TARGET);
  target.run(data, size);
  return 0;
}
