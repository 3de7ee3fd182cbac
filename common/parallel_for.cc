#include "common/parallel_for.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace slung {

int ResolveJobs(int jobs) {
  if (jobs > 0) return jobs;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw == 0 ? 1 : static_cast<int>(hw);
}

void ParallelFor(int n, const ParallelForOptions& options, const std::function<void(int)>& task) {
  if (n <= 0) return;
  std::vector<std::exception_ptr> errors(n);
  std::atomic<int> next{0};
  std::atomic<bool> stopped{false};
  std::mutex mutex;  // serialises `progress` and `cancel`
  auto worker = [&]() {
    while (!stopped.load()) {
      if (options.cancel) {
        std::lock_guard<std::mutex> lock(mutex);
        if (options.cancel()) {
          stopped = true;
          return;
        }
      }
      const int i = next++;
      if (i >= n) return;
      try {
        task(i);
        if (options.progress) {
          std::lock_guard<std::mutex> lock(mutex);
          options.progress(i);
        }
      } catch (...) {
        errors[i] = std::current_exception();
        if (options.stop_on_error) stopped = true;
      }
    }
  };
  const int threads = std::max(1, std::min(ResolveJobs(options.jobs), n));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

void ParallelFor(int n, int jobs, const std::function<void(int)>& task) {
  ParallelForOptions options;
  options.jobs = jobs;
  ParallelFor(n, options, task);
}

}  // namespace slung
