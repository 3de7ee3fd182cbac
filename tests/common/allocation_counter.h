#pragma once

// Replaces the global operator new/delete to count heap allocations, so a test can prove that
// a hot path allocates nothing. Include in exactly one translation unit of a test executable.

#include <atomic>
#include <cstdlib>
#include <new>

namespace slung::test {
inline std::atomic<long> g_allocation_count{0};
/// Number of operator-new calls so far in this process.
inline long AllocationCount() { return g_allocation_count.load(); }
}  // namespace slung::test

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  ++slung::test::g_allocation_count;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop
