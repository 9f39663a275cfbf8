// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "solver/batch.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <system_error>
#include <thread>

#include "solver/solver.h"

namespace ikopt {

std::vector<SolveResult> SolveBatch(const std::vector<const Problem*>& problems,
                                    const SolverOptions& options, const std::string& solver_name,
                                    int threads) {
  const int n = static_cast<int>(problems.size());
  std::vector<SolveResult> results(n);
  if (n == 0) return results;
  if (!MakeSolver(solver_name)) {
    for (int i = 0; i < n; ++i) {
      results[i].status = SolveStatus::kInvalidInput;
      results[i].message = "solver_name: unknown solver '" + solver_name + "'";
      if (problems[i]) results[i].q = problems[i]->seed();
    }
    return results;
  }
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::min(threads, n);

  std::atomic<int> next{0};
  // Each worker owns its solver; problem i always gets options.seed + i.
  auto work = [&] {
    std::unique_ptr<Solver> solver = MakeSolver(solver_name);
    SolverOptions local = options;
    for (int i = next.fetch_add(1); i < n; i = next.fetch_add(1)) {
      if (!problems[i]) {
        results[i].status = SolveStatus::kInvalidInput;
        results[i].message = "problems[" + std::to_string(i) + "]: null";
        continue;
      }
      local.seed = options.seed + static_cast<std::uint64_t>(i);
      results[i] = solver->Solve(*problems[i], local);
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(threads - 1);
  for (int t = 1; t < threads; ++t) {
    try {
      pool.emplace_back(work);
    } catch (const std::system_error&) {
      break;  // could not start more threads: the others and this one share the work
    }
  }
  work();
  for (std::thread& t : pool) t.join();
  return results;
}

std::vector<SolveResult> SolveBatch(const std::vector<Problem>& problems,
                                    const SolverOptions& options, const std::string& solver_name,
                                    int threads) {
  std::vector<const Problem*> ptrs;
  ptrs.reserve(problems.size());
  for (const Problem& p : problems) ptrs.push_back(&p);
  return SolveBatch(ptrs, options, solver_name, threads);
}

}  // namespace ikopt
