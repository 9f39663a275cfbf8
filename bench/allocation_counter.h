// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// A counting allocator for benchmarks and tests: linking bench/allocation_counter.cc into an
// executable replaces malloc, calloc, realloc, free and the aligned allocators for the whole
// process (glibc interposition; each call forwards to glibc's own __libc_* function), so every
// heap allocation is counted whoever makes it: operator new (libstdc++ calls malloc), Eigen's
// dense storage (std::malloc), std::string, std::vector, third-party code.
//
//   const int64_t before = AllocationCount();
//   ... the code under test ...
//   const int64_t allocations = AllocationCount() - before;
//
// Counts are per thread (a thread_local counter), so a counted region on one thread does not
// see allocations of others. Not available in sanitizer builds (ASan/TSan replace malloc
// themselves): there AllocationCounterActive() is false and the count stays 0.
#pragma once

#include <cstdint>

namespace ikopt {

/// Heap allocations (malloc, calloc, realloc, aligned allocation) made by this thread so far.
std::int64_t AllocationCount();
/// False where the counter could not be installed (sanitizer builds).
bool AllocationCounterActive();

}  // namespace ikopt
