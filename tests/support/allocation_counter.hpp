#pragma once
// Heap allocations counted for the allocation-free tests. Eigen allocates with malloc (not operator new)
// and the library is compiled without EIGEN_RUNTIME_NO_MALLOC, so allocation_counter.cpp defines malloc,
// calloc, realloc, aligned_alloc, memalign and posix_memalign for the test executable that uses it, counting
// and forwarding to glibc (operator new goes through malloc, aligned operator new through aligned_alloc).
// Only with glibc and without AddressSanitizer or ThreadSanitizer, which own malloc themselves.
#include <cstdlib>  // defines __GLIBC__ on glibc

#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
#define HOLOTRACK_COUNT_MALLOC 1
#endif

namespace holotrack::test {

// Calls of the allocation functions above so far in this process (0 when counting is unavailable).
long allocation_count();

// Calls f and returns how many allocations it made (the tests are single-threaded while they count).
template <typename F>
long allocations_during(F&& f) {
  const long before = allocation_count();
  f();
  return allocation_count() - before;
}

}  // namespace holotrack::test
