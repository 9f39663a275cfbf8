// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// ThreadCpuMicroseconds: the CPU time the calling thread has used (CLOCK_THREAD_CPUTIME_ID), µs.
// Unlike wall time it excludes the time the thread waited for a core, so per-frame statistics
// of a loaded machine still show the solver's own cost.
//
// Thread-safety: reentrant (each thread reads its own clock).
#pragma once

#include <ctime>

namespace ikopt {

inline double ThreadCpuMicroseconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

}  // namespace ikopt
