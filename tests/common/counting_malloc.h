// Counts heap allocations for the real-time "no allocation per tick" tests.
//
// Counted: malloc / calloc / realloc, wrapped by the linker, and the global
// operator new (replaced here), so that Eigen's allocations (which call malloc
// directly) count as well as the standard library's. Link the test with
//   steplab_wrap_malloc(<target>)        (cmake/SteplabHelpers.cmake)
// which adds -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc.
//
// This header DEFINES the wrappers and the global operators: include it in
// exactly one translation unit of a test executable of its own.
#ifndef STEPLAB_TESTS_COMMON_COUNTING_MALLOC_H_
#define STEPLAB_TESTS_COMMON_COUNTING_MALLOC_H_

#include <atomic>
#include <cstdlib>
#include <new>

namespace steplab::test_support {

inline std::atomic<long> g_allocations{0};

// Allocations so far (all threads).
inline long AllocationCount() { return g_allocations.load(); }

// Allocations made by f().
template <typename F>
long CountAllocations(F&& f) {
  const long before = AllocationCount();
  f();
  return AllocationCount() - before;
}

}  // namespace steplab::test_support

extern "C" {
void* __real_malloc(std::size_t size);
void* __real_calloc(std::size_t n, std::size_t size);
void* __real_realloc(void* p, std::size_t size);
void* __wrap_malloc(std::size_t size) {
  ++steplab::test_support::g_allocations;
  return __real_malloc(size);
}
void* __wrap_calloc(std::size_t n, std::size_t size) {
  ++steplab::test_support::g_allocations;
  return __real_calloc(n, size);
}
void* __wrap_realloc(void* p, std::size_t size) {
  ++steplab::test_support::g_allocations;
  return __real_realloc(p, size);
}
}

// The replacements pair malloc with free; GCC cannot see that they replace
// the global operators and warns about a mismatch.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

void* operator new(std::size_t size) {
  ++steplab::test_support::g_allocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

#endif  // STEPLAB_TESTS_COMMON_COUNTING_MALLOC_H_
