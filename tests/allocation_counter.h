#pragma once
// Counts heap allocations, for the "allocates nothing in the steady state"
// tests. It replaces the global operator new and delete, so include it from
// exactly one source file of a test binary (each suite is one file).
//
// GCC warns that the matching operator delete frees with std::free memory it
// believes came from new; both sides are ours, so the warning is false. The
// pragma covers the rest of the including file: include this header first.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif

#include <atomic>
#include <cstdlib>
#include <new>

namespace gp::test {

inline std::atomic<bool> g_count_allocations{false};
inline std::atomic<long> g_allocations{0};

// The number of heap allocations `fn()` made.
template <class F>
long allocations_during(F&& fn) {
  g_allocations = 0;
  g_count_allocations = true;
  fn();
  g_count_allocations = false;
  return g_allocations;
}

}  // namespace gp::test

void* operator new(std::size_t size) {
  if (gp::test::g_count_allocations) ++gp::test::g_allocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
