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

void* operator new(std::size_t n) {
  ++oms::testing::AllocationCounter();
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
