#pragma once

#include <functional>

namespace slung {

/// `jobs` if positive, else std::thread::hardware_concurrency() (at least 1).
int ResolveJobs(int jobs);

/// Runs task(i) for i in [0, n) on up to `jobs` threads (the caller's thread is one of them).
/// Tasks must write only their own results, so the outcome does not depend on scheduling. If
/// tasks throw, every task still runs and the exception of the lowest failing i is rethrown,
/// so the error reported does not depend on scheduling either.
void ParallelFor(int n, int jobs, const std::function<void(int)>& task);

}  // namespace slung
