// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// The C++ side of python/bench/overhead.py: the same targets, solved without Python.
//   - per call: the C++ call behind ChainIK.solve (ChainIk::Solve, python/src/chain_ik.h) in a
//     loop, each call timed with std::chrono::steady_clock, and the solver's own time_s;
//   - batches: the C++ SolveBatch (solver/batch.h) over problems built beforehand by
//     ChainProblem::MakeProblem (the construction is not timed), and ChainIk::SolveMany (what
//     ChainIK.solve_many runs once the GIL is released), for each thread count, best of R.
// The embedded Panda, panda_link0 -> panda_link8, ChainIK's defaults (5 ms cap, eps 1e-5) or a
// restart budget; restart seed SEED + i for target i.
//
// Usage: ikopt_py_batch_reference TARGETS.f64 SEED MAX_RESTARTS REPEATS PER_CALL [THREADS...]
//   PER_CALL: 1 to time the per-call loop, 0 to skip it (per_call_us is then empty).
//   TARGETS.f64: N row-major 4x4 poses X_BT as raw float64 (numpy's ndarray.tofile).
// Prints one JSON object: {"per_call_us": [N], "per_call_solve_us": [N], "batch": [{"threads",
// "solve_batch_s", "solve_many_s"}]}.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "../src/chain_ik.h"
#include "io/urdf_loader.h"
#include "solver/batch.h"

namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point t0, Clock::time_point t1) {
  return std::chrono::duration<double>(t1 - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 6) {
    std::fprintf(stderr, "usage: %s TARGETS.f64 SEED MAX_RESTARTS REPEATS PER_CALL [THREADS...]\n",
                 argv[0]);
    return 2;
  }
  std::ifstream g(argv[1], std::ios::binary | std::ios::ate);
  const std::streamsize bytes = g.tellg();
  g.seekg(0);
  std::vector<double> data(bytes / sizeof(double));
  g.read(reinterpret_cast<char*>(data.data()), bytes);
  if (!g || data.empty() || data.size() % 16 != 0) {
    std::fprintf(stderr, "%s: expected N x 16 float64 values\n", argv[1]);
    return 1;
  }
  const std::uint64_t seed = std::strtoull(argv[2], nullptr, 10);
  const int max_restarts = std::atoi(argv[3]);
  const int repeats = std::max(1, std::atoi(argv[4]));
  std::vector<int> thread_counts;
  const bool per_call = std::atoi(argv[5]) != 0;
  for (int k = 6; k < argc; ++k) thread_counts.push_back(std::atoi(argv[k]));

  std::vector<Eigen::Isometry3d> targets(data.size() / 16);
  for (size_t t = 0; t < targets.size(); ++t) {
    Eigen::Matrix4d M;
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) M(r, c) = data[16 * t + 4 * r + c];
    }
    targets[t].matrix() = M;
  }
  const int N = static_cast<int>(targets.size());

  ikopt::python::ChainIkOptions o;
  o.max_restarts = max_restarts;
  o.random_seed = seed;
  const auto sk = std::make_shared<const ikopt::Skeleton>(ikopt::LoadDefaultModel());
  const ikopt::python::ChainIk ik(sk, "panda_link0", "panda_link8", o);
  const int n = ik.num_dofs();

  // Per call.
  std::vector<double> call_us(per_call ? N : 0), solve_us(per_call ? N : 0);
  ik.Solve(targets[0], nullptr, seed);  // warm-up: the workspace is made
  for (int t = 0; t < static_cast<int>(call_us.size()); ++t) {
    const auto t0 = Clock::now();
    const ikopt::python::ChainSolve s = ik.Solve(targets[t], nullptr, seed + t);
    const auto t1 = Clock::now();
    call_us[t] = 1e6 * Seconds(t0, t1);
    solve_us[t] = 1e6 * s.result.time_s;
  }

  // Batches.
  std::vector<ikopt::Problem> problems;
  problems.reserve(N);
  for (const Eigen::Isometry3d& X_BT : targets) problems.push_back(ik.chain().MakeProblem(X_BT));
  std::vector<double> q(static_cast<size_t>(N) * n), pe(N), re(N), ts(N);
  std::unique_ptr<bool[]> conv(new bool[N]);
  std::vector<int> it(N), rs(N);
  std::vector<ikopt::SolveStatus> st(N);
  ikopt::python::ChainBatchOut out{q.data(),   pe.data(), re.data(), ts.data(),
                                   conv.get(), it.data(), rs.data(), st.data()};
  std::printf("{\"per_call_us\": [");
  for (size_t t = 0; t < call_us.size(); ++t) std::printf("%s%.4f", t ? ", " : "", call_us[t]);
  std::printf("],\n \"per_call_solve_us\": [");
  for (size_t t = 0; t < solve_us.size(); ++t) std::printf("%s%.4f", t ? ", " : "", solve_us[t]);
  std::printf("],\n \"batch\": [");
  for (size_t k = 0; k < thread_counts.size(); ++k) {
    const int threads = thread_counts[k];
    double best_batch = std::numeric_limits<double>::infinity(), best_many = best_batch;
    for (int r = 0; r < repeats; ++r) {
      auto t0 = Clock::now();
      const std::vector<ikopt::SolveResult> results =
          ikopt::SolveBatch(problems, ik.MakeSolverOptions(seed), o.solver, threads);
      auto t1 = Clock::now();
      best_batch = std::min(best_batch, Seconds(t0, t1));
      t0 = Clock::now();
      ik.SolveMany(targets, nullptr, nullptr, threads, seed, out);
      t1 = Clock::now();
      best_many = std::min(best_many, Seconds(t0, t1));
    }
    std::printf("%s{\"threads\": %d, \"solve_batch_s\": %.6f, \"solve_many_s\": %.6f}",
                k ? ", " : "", threads, best_batch, best_many);
  }
  std::printf("]}\n");
  return 0;
}
