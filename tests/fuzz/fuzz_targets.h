#pragma once

// The fuzz targets of slung's readers: each takes arbitrary bytes as the contents of one input
// file and must either accept them or throw ConfigError (the exit-2 path); anything else (a
// crash, another exception, a sanitizer report, a hang) is a bug. libfuzzer_main.cc wraps one
// target for libFuzzer (`make fuzz`); fuzz_corpus_test.cc replays the corpus in `make test`.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace slung::fuzz {

struct FuzzTarget {
  std::string name;   // also the corpus folder: tests/fuzz/corpus/<name>/
  std::string seeds;  // a folder of examples/ whose files seed it ("" for none)
  void (*run)(const std::uint8_t* data, std::size_t size);
};

/// scenario, schedule, design, sweep, journal, simulate (the scenario, --set and the closed loop
/// wired and evaluated once, without flying).
const std::vector<FuzzTarget>& FuzzTargets();

/// The target called `name`; aborts if there is none.
const FuzzTarget& FindFuzzTarget(const std::string& name);

}  // namespace slung::fuzz
