// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Written here: glibc has no allocation-count API (its malloc hooks were removed in 2.34), and
// the tools that count (valgrind, heaptrack) cannot be asserted on from a test or a benchmark
// counter. The replacement functions only count and forward to glibc's allocator.
#include "bench/allocation_counter.h"

#include <cerrno>
#include <cstddef>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define IKOPT_ALLOCATION_COUNTER 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define IKOPT_ALLOCATION_COUNTER 0
#endif
#endif
#ifndef IKOPT_ALLOCATION_COUNTER
#if defined(__GLIBC__) || defined(__linux__)
#define IKOPT_ALLOCATION_COUNTER 1
#else
#define IKOPT_ALLOCATION_COUNTER 0
#endif
#endif

namespace {
thread_local std::int64_t g_count = 0;
}  // namespace

namespace ikopt {
std::int64_t AllocationCount() { return g_count; }
bool AllocationCounterActive() { return IKOPT_ALLOCATION_COUNTER != 0; }
}  // namespace ikopt

#if IKOPT_ALLOCATION_COUNTER
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void __libc_free(void* p);

void* malloc(std::size_t size) {
  ++g_count;
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  ++g_count;
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  ++g_count;
  return __libc_realloc(p, size);
}
void free(void* p) { __libc_free(p); }
void* memalign(std::size_t alignment, std::size_t size) {
  ++g_count;
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  ++g_count;
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  if (alignment < sizeof(void*) || (alignment & (alignment - 1)) != 0) return EINVAL;
  ++g_count;
  void* p = __libc_memalign(alignment, size);
  if (!p && size != 0) return ENOMEM;
  *out = p;
  return 0;
}
}
#endif
