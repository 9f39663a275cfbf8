// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// SolveBatch: many independent problems solved over a small pool of std::threads.
//
// Determinism: problem i is solved with a copy of the options whose restart seed is
// options.seed + i (wrapping on overflow), by a solver object private to the worker thread
// that picks it up. A Solve depends only on (problem, options, solver name), never on the
// thread, the order of pick-up or earlier solves of the same solver object, so the results are
// bit-identical for any thread count, 1 included (as long as no wall-clock limit,
// options.time_limit_s, is set: that one depends on the machine's load by nature).
//
// Thread-safety: the problems (and the skeletons they share) are only read; they must not be
// modified while SolveBatch runs. Never throws for a bad problem: a null problem or an unknown
// solver name gives kInvalidInput results naming the field ("problems[3]: null",
// "solver_name: unknown solver 'x'"); if threads cannot be started, the remaining problems are
// solved on the calling thread.
#pragma once

#include <string>
#include <vector>

#include "solver/problem.h"
#include "solver/solve_result.h"
#include "solver/solver_options.h"

namespace ikopt {

/// Solves every problem with solver `solver_name` (as MakeSolver) using up to `threads`
/// threads (≤ 0: std::thread::hardware_concurrency(); never more than the problems).
/// Result i belongs to problems[i].
[[nodiscard]] std::vector<SolveResult> SolveBatch(const std::vector<const Problem*>& problems,
                                                  const SolverOptions& options,
                                                  const std::string& solver_name = "default",
                                                  int threads = 0);
/// Same, over problems held by value.
[[nodiscard]] std::vector<SolveResult> SolveBatch(const std::vector<Problem>& problems,
                                                  const SolverOptions& options,
                                                  const std::string& solver_name = "default",
                                                  int threads = 0);

}  // namespace ikopt
