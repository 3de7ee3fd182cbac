#include "common/parallel_for.h"

#include <gtest/gtest.h>

#include <atomic>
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

TEST(ParallelForTest, CancelStopsNewTasksAndIsNotPolledAgain) {
  ParallelForOptions options;
  options.jobs = 1;
  int ran = 0, polls = 0;
  options.cancel = [&] {
    ++polls;
    return ran == 3;
  };
  ParallelFor(10, options, [&](int) { ++ran; });
  EXPECT_EQ(ran, 3);
  EXPECT_EQ(polls, 4);

  // With several threads a task already past its poll may still start, one per other thread.
  for (int jobs : {2, 4}) {
    options.jobs = jobs;
    std::atomic<int> started{0};
    int started_at_cancel = -1;
    options.cancel = [&] {
      if (started.load() < 20) return false;
      EXPECT_EQ(started_at_cancel, -1) << "polled after it returned true";
      started_at_cancel = started.load();
      return true;
    };
    ParallelFor(1000, options, [&](int) { ++started; });
    ASSERT_GE(started_at_cancel, 20);
    EXPECT_LE(started.load(), started_at_cancel + jobs - 1);
  }
}

TEST(ParallelForTest, ProgressIsCalledOnceForEachSuccessfulTaskOneAtATime) {
  for (int jobs : {1, 3}) {
    ParallelForOptions options;
    options.jobs = jobs;
    std::vector<int> reported(50, 0);
    std::atomic<int> inside{0};
    int calls = 0;  // not atomic: progress is serialised
    options.progress = [&](int i) {
      EXPECT_EQ(++inside, 1);
      ++calls;
      ++reported[i];
      --inside;
    };
    EXPECT_THROW(ParallelFor(50, options,
                             [&](int i) {
                               if (i % 10 == 7) throw std::runtime_error("x");
                             }),
                 std::runtime_error);
    EXPECT_EQ(calls, 45) << "jobs " << jobs;
    for (int i = 0; i < 50; ++i) EXPECT_EQ(reported[i], i % 10 == 7 ? 0 : 1) << i;
  }
}

TEST(ParallelForTest, StopOnErrorStartsNoNewTaskAfterAFailure) {
  ParallelForOptions options;
  options.jobs = 1;
  options.stop_on_error = true;
  std::vector<int> ran(10, 0);
  try {
    ParallelFor(10, options, [&](int i) {
      ran[i] = 1;
      if (i == 3) throw std::runtime_error("task 3");
    });
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "task 3");
  }
  EXPECT_EQ(ran, (std::vector<int>{1, 1, 1, 1, 0, 0, 0, 0, 0, 0}));
}

TEST(ParallelForTest, TheErrorReportedIsTheLowestIndexWhateverTheScheduling) {
  // Later indices fail first in time: the one reported is still the lowest index.
  for (int jobs : {1, 2, 4}) {
    for (int repeat = 0; repeat < 5; ++repeat) {
      ParallelForOptions options;
      options.jobs = jobs;
      options.progress = [](int) {};
      options.cancel = [] { return false; };
      try {
        ParallelFor(40, options, [&](int i) {
          if (i % 5 == 2) throw std::runtime_error("task " + std::to_string(i));
        });
        FAIL();
      } catch (const std::runtime_error& e) {
        EXPECT_STREQ(e.what(), "task 2") << "jobs " << jobs;
      }
    }
  }
}

TEST(ParallelForTest, ResolveJobs) {
  EXPECT_EQ(ResolveJobs(3), 3);
  EXPECT_GE(ResolveJobs(0), 1);
}

}  // namespace
}  // namespace slung
