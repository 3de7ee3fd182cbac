// Replays the fuzz corpus (tests/fuzz/corpus/<target>/ and the example files that seed each
// target) through every target of fuzz_targets.h: in `make test` with the normal compiler, so a
// crash the fuzzer once found stays fixed. Under SANITIZE=1 the same inputs run instrumented.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "slung_source_paths.h"
#include "tests/fuzz/fuzz_targets.h"

namespace {

namespace fs = std::filesystem;

std::vector<fs::path> Inputs(const slung::fuzz::FuzzTarget& target) {
  std::vector<fs::path> files;
  const fs::path root(SLUNG_SOURCE_DIR);
  std::vector<fs::path> dirs = {root / "tests/fuzz/corpus" / target.name};
  if (!target.seeds.empty()) dirs.push_back(root / "examples" / target.seeds);
  for (const fs::path& dir : dirs) {
    if (dir.empty() || !fs::is_directory(dir)) continue;
    for (const auto& e : fs::directory_iterator(dir)) {
      if (e.is_regular_file()) files.push_back(e.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

class FuzzCorpusTest : public ::testing::TestWithParam<slung::fuzz::FuzzTarget> {};

TEST_P(FuzzCorpusTest, EveryInputIsAcceptedOrRefusedCleanly) {
  const std::vector<fs::path> inputs = Inputs(GetParam());
  ASSERT_FALSE(inputs.empty()) << "no corpus for " << GetParam().name;
  for (const fs::path& file : inputs) {
    SCOPED_TRACE(file.string());
    std::ifstream in(file, std::ios::binary);
    std::stringstream bytes;
    bytes << in.rdbuf();
    const std::string data = bytes.str();
    // Throws (failing the test) for anything but a ConfigError; a crash fails the executable.
    EXPECT_NO_THROW(
        GetParam().run(reinterpret_cast<const std::uint8_t*>(data.data()), data.size()));
  }
}

INSTANTIATE_TEST_SUITE_P(AllReaders, FuzzCorpusTest,
                         ::testing::ValuesIn(slung::fuzz::FuzzTargets()),
                         [](const auto& info) { return info.param.name; });

}  // namespace
