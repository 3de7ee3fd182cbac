#pragma once

#include <functional>

namespace slung {

/// `jobs` if positive, else std::thread::hardware_concurrency() (at least 1).
int ResolveJobs(int jobs);

/// How ParallelFor schedules and reports.
struct ParallelForOptions {
  int jobs = 0;  ///< threads, the caller's included; 0: ResolveJobs(0)
  /// Called with i after task(i) returned normally; serialised (one call at a time, from any
  /// thread). An exception it throws counts as task i's.
  std::function<void(int)> progress;
  /// Polled (serialised with `progress`) before each task starts: once it returns true no new
  /// task starts, and it is not polled again.
  std::function<bool()> cancel;
  /// A failing task stops new tasks from starting, as `cancel` does; otherwise every task runs.
  bool stop_on_error = false;
};

/// Runs task(i) for i in [0, n) on up to `options.jobs` threads (the caller's thread is one of
/// them). Tasks must write only their own results, so the outcome does not depend on scheduling.
/// If tasks throw, the exception of the lowest failing i is rethrown once every started task has
/// finished, so the error reported does not depend on scheduling either (with stop_on_error, or
/// a `cancel` that may fire, which tasks ran can).
void ParallelFor(int n, const ParallelForOptions& options, const std::function<void(int)>& task);

/// ParallelFor with only `jobs` set: every task runs.
void ParallelFor(int n, int jobs, const std::function<void(int)>& task);

}  // namespace slung
