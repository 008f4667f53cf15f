#pragma once
// Heap allocations counted for the allocation-free tests. Eigen allocates with malloc (not operator new)
// and the library is compiled without EIGEN_RUNTIME_NO_MALLOC, so allocation_counter.cpp defines malloc,
// calloc and realloc for the test executable that uses it, counting and forwarding to glibc (operator new
// goes through malloc too). Only with glibc and without AddressSanitizer, which owns malloc itself.
#include <cstdlib>  // defines __GLIBC__ on glibc

#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
#define HOLOTRACK_COUNT_MALLOC 1
#endif

namespace holotrack::test {

// Calls of malloc, calloc and realloc so far in this process (0 when counting is unavailable).
long allocation_count();

}  // namespace holotrack::test
