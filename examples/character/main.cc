// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// The lecture's character-IK cases (examples/character/lecture_cases.h) as a program:
//   character_cases [BVH] [LIMITS] [OUT_DIR]
// defaults: ../shared/models/bvh_cmu/131_01.bvh (the shared models beside the clone),
// data/limits/cmu_limits.json, "." (run from the source tree). Prints each case's checks and
// writes <case>.svg into OUT_DIR. Exit code 0 if every case converged and passed its checks.
#include <exception>
#include <iostream>
#include <string>

#include "examples/character/lecture_cases.h"
#include "io/atomic_file.h"

int main(int argc, char** argv) {
  const std::string bvh = argc > 1 ? argv[1] : "../shared/models/bvh_cmu/131_01.bvh";
  const std::string limits = argc > 2 ? argv[2] : "data/limits/cmu_limits.json";
  const std::string out_dir = argc > 3 ? argv[3] : ".";
  try {
    const ikopt::character::Figure figure = ikopt::character::LoadFigure(bvh, limits);
    bool all_ok = true;
    for (const ikopt::character::CaseResult& c : ikopt::character::AllCases(figure)) {
      std::cout << c.name << ": " << c.description << "\n";
      for (const ikopt::SolveResult& r : c.results) {
        std::cout << "  solve: " << ikopt::SolveStatusName(r.status) << ", " << r.iterations
                  << " iterations, " << r.time_s * 1e3 << " ms\n";
      }
      for (const ikopt::character::CaseCheck& k : c.checks) {
        std::cout << "  " << (k.ok() ? "ok   " : "FAIL ") << k.what << ": " << k.value << " (limit "
                  << k.limit << ")\n";
      }
      const std::string path = out_dir + "/" + c.name + ".svg";
      auto w = ikopt::WriteFileAtomically(path, c.svg);
      if (!w.ok()) {
        std::cerr << "character_cases: " << w.error() << "\n";
        return 1;
      }
      std::cout << "  wrote " << path << "\n";
      all_ok = all_ok && c.ok();
    }
    return all_ok ? 0 : 3;
  } catch (const std::exception& e) {
    std::cerr << "character_cases: " << e.what() << "\n";
    return 1;
  }
}
