#include "common/parallel_for.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace slung {
namespace {

TEST(ParallelForTest, EveryIndexRunsOnceWhateverTheThreadCount) {
  for (int jobs : {1, 2, 7}) {
    std::vector<int> count(100, 0);
    ParallelFor(100, jobs, [&](int i) { ++count[i]; });
    for (int c : count) EXPECT_EQ(c, 1) << "jobs " << jobs;
  }
  ParallelFor(0, 2, [](int) { FAIL(); });
}

TEST(ParallelForTest, RethrowsTheLowestFailingIndexAfterRunningAll) {
  for (int jobs : {1, 3}) {
    std::vector<int> ran(20, 0);
    try {
      ParallelFor(20, jobs, [&](int i) {
        ran[i] = 1;
        if (i == 5 || i == 12) throw std::runtime_error("task " + std::to_string(i));
      });
      FAIL();
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "task 5");
    }
    for (int r : ran) EXPECT_EQ(r, 1);
  }
}

TEST(ParallelForTest, ResolveJobs) {
  EXPECT_EQ(ResolveJobs(3), 3);
  EXPECT_GE(ResolveJobs(0), 1);
}

}  // namespace
}  // namespace slung
