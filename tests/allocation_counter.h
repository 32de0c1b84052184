#pragma once

// Counts heap allocations, to check that a hot loop allocates nothing: include in exactly one file of a test
// executable (it replaces the global operator new and delete), then compare AllocationCount() around the loop.

#include <atomic>
#include <cstdlib>
#include <new>

namespace oms::testing {
inline std::atomic<long>& AllocationCounter() {
  static std::atomic<long> count{0};
  return count;
}
inline long AllocationCount() { return AllocationCounter().load(); }
}  // namespace oms::testing

// GCC (-O2, sanitizers on) inlines these into callers and then sees free() of a pointer from operator new: the
// replacement pair is consistent (malloc/free underneath), so that warning does not apply here
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
[[gnu::noinline]] void* operator new(std::size_t n) {
  ++oms::testing::AllocationCounter();
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
