// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "solver/batch.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <system_error>
#include <thread>

#include "solver/solver.h"

namespace ikopt {

int BatchThreads(int n, int threads) {
  if (n <= 0) return 0;
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return std::min(threads, n);
}

void RunBatch(int n, int threads, const std::function<void(int worker, int i)>& work) {
  const int workers = BatchThreads(n, threads);
  if (workers == 0) return;
  std::atomic<int> next{0};
  auto loop = [&](int worker) {
    for (int i = next.fetch_add(1); i < n; i = next.fetch_add(1)) work(worker, i);
  };
  std::vector<std::thread> pool;
  pool.reserve(workers - 1);
  for (int w = 1; w < workers; ++w) {
    try {
      pool.emplace_back(loop, w);
    } catch (const std::system_error&) {
      break;  // could not start more threads: the others and this one share the work
    }
  }
  loop(0);
  for (std::thread& t : pool) t.join();
}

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
  // Each worker owns its solver (made on its first problem); problem i always gets
  // options.seed + i.
  struct alignas(64) Worker {  // a cache line of its own: written by one thread only
    std::unique_ptr<Solver> solver;
    SolverOptions options;
  };
  std::vector<Worker> workers(BatchThreads(n, threads));
  RunBatch(n, threads, [&](int w, int i) {
    if (!problems[i]) {
      results[i].status = SolveStatus::kInvalidInput;
      results[i].message = "problems[" + std::to_string(i) + "]: null";
      return;
    }
    Worker& worker = workers[w];
    if (!worker.solver) {
      worker.solver = MakeSolver(solver_name);
      worker.options = options;
    }
    worker.options.seed = options.seed + static_cast<std::uint64_t>(i);
    worker.solver->Solve(*problems[i], worker.options, &results[i]);
  });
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
