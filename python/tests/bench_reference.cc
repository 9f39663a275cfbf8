// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Test helper for python/tests/test_chain_ik.py: runs `ikopt bench`'s harness (RunBench,
// ikopt's default solver only, a deterministic restart budget) and prints every target and
// answer exactly, as C hex floats, so that ChainIK's answers can be compared bit for bit.
//
// Usage: ikopt_py_bench_reference MODEL|- BASE TIP TRIALS SEED MAX_RESTARTS [floating]
// Output: "joints <name>...", then per trial "T <16 numbers, row-major X_BT>",
//         "Q <n chain values>", "E <position error> <rotation error> <success 0/1>".
#include <cstdio>
#include <cstdlib>
#include <string>

#include "bench/harness.h"

int main(int argc, char** argv) {
  if (argc < 7) {
    std::fprintf(stderr, "usage: %s MODEL|- BASE TIP TRIALS SEED MAX_RESTARTS [floating]\n",
                 argv[0]);
    return 2;
  }
  ikopt::bench::BenchOptions o;
  o.model_path = std::string(argv[1]) == "-" ? "" : argv[1];
  o.base = argv[2];
  o.tip = argv[3];
  o.trials = std::atoi(argv[4]);
  o.seed = std::strtoull(argv[5], nullptr, 10);
  o.max_restarts = std::atoi(argv[6]);
  o.floating_base = argc > 7 && std::string(argv[7]) == "floating";
  o.solvers = {"default"};
  o.keep_answers = true;
  const auto report = ikopt::bench::RunBench(o);
  if (!report.ok()) {
    std::fprintf(stderr, "%s\n", report.error().c_str());
    return 1;
  }
  const ikopt::bench::BenchReport& r = report.value();
  std::printf("joints");
  for (const std::string& n : r.joint_names) std::printf(" %s", n.c_str());
  std::printf("\n");
  const ikopt::bench::SolverReport& s = r.results.at(0);
  for (int t = 0; t < r.trials; ++t) {
    const Eigen::Matrix4d M = r.targets[t].matrix();
    std::printf("T");
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j) std::printf(" %a", M(i, j));
    }
    std::printf("\nQ");
    const ikopt::bench::SolveRecord& rec = s.records[t];
    for (Eigen::Index k = 0; k < rec.q.size(); ++k) std::printf(" %a", rec.q[k]);
    std::printf("\nE %a %a %d\n", rec.position_error, rec.rotation_error, rec.success ? 1 : 0);
  }
  return 0;
}
