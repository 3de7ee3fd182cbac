#pragma once

// Counts heap allocations so a test can prove that a hot path allocates nothing. Both the
// global operator new and malloc/calloc/realloc are interposed (Eigen allocates with malloc),
// forwarding to glibc. Sanitizer builds intercept these functions themselves, so there the
// counter is disabled and kAllocationCounting is false (tests should GTEST_SKIP).
// Include in exactly one translation unit of a test executable.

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
inline std::atomic<long> g_allocation_count{0};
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

#if SLUNG_COUNT_ALLOCATIONS
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* pointer, std::size_t size);
void __libc_free(void* pointer);

void* malloc(std::size_t size) noexcept {
  slung::test::g_allocation_count.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) noexcept {
  slung::test::g_allocation_count.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(count, size);
}
void* realloc(void* pointer, std::size_t size) noexcept {
  slung::test::g_allocation_count.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(pointer, size);
}
void free(void* pointer) noexcept { __libc_free(pointer); }
}  // extern "C"

void* operator new(std::size_t size) {
  slung::test::g_allocation_count.fetch_add(1, std::memory_order_relaxed);
  void* p = __libc_malloc(size == 0 ? 1 : size);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __libc_free(p); }
#endif
