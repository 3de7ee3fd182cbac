#pragma once

// Counts heap allocations so a test can prove that a hot path allocates nothing. Both the
// global operator new and malloc/calloc/realloc are interposed (Eigen allocates with malloc),
// forwarding to glibc. Sanitizer builds intercept these functions themselves, so there the
// counter is disabled and kAllocationCounting is false (tests should GTEST_SKIP).
// The interposers are in allocation_counter.cc, linked into every test executable.

#include <atomic>
#include <cstddef>
#include <new>

#if defined(__SANITIZE_ADDRESS__)
#define SLUNG_COUNT_ALLOCATIONS 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SLUNG_COUNT_ALLOCATIONS 0
#endif
#endif
#ifndef SLUNG_COUNT_ALLOCATIONS
#define SLUNG_COUNT_ALLOCATIONS 1
#endif

namespace slung::test {
extern std::atomic<long> g_allocation_count;
inline constexpr bool kAllocationCounting = SLUNG_COUNT_ALLOCATIONS != 0;
/// Number of heap allocations so far in this process.
inline long AllocationCount() { return g_allocation_count.load(std::memory_order_relaxed); }

/// Counts the heap allocations made between its construction and count().
class AllocationScope {
 public:
  AllocationScope() : start_(AllocationCount()) {}
  long count() const { return AllocationCount() - start_; }

 private:
  long start_;
};

/// The number of heap allocations made while `body` runs.
template <class F>
long CountAllocations(F&& body) {
  const AllocationScope scope;
  body();
  return scope.count();
}
}  // namespace slung::test
