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

#include <functional>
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
/// The number of worker threads a batch of n items runs on with `threads` requested (≤ 0:
/// std::thread::hardware_concurrency()); between 1 and n (0 when n is 0).
int BatchThreads(int n, int threads);

/// The thread pool behind SolveBatch, for callers whose per-item work is more than a Solve
/// (e.g. building problem i from a target and checking its answer on the worker threads, so
/// that no serial pass precedes or follows the parallel one): calls work(worker, i) exactly
/// once for every i in [0, n), on BatchThreads(n, threads) threads, the calling thread being
/// worker 0; `worker` (in [0, BatchThreads(n, threads))) names the calling thread, for
/// scratch private to it (a Solver, a Problem, a Kinematics). Items are handed out one at a
/// time in increasing order (a single atomic counter), so a slow item never holds up others.
/// If threads cannot be started, the started ones share the work. `work` must not throw.
void RunBatch(int n, int threads, const std::function<void(int worker, int i)>& work);

/// Same, over problems held by value.
[[nodiscard]] std::vector<SolveResult> SolveBatch(const std::vector<Problem>& problems,
                                                  const SolverOptions& options,
                                                  const std::string& solver_name = "default",
                                                  int threads = 0);

}  // namespace ikopt
