// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// libFuzzer target for the JSON goal-file reader (io/goal_file.h) on the embedded default
// model; the checks are fuzz::CheckGoalFile (fuzz_targets.h).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "tests/fuzz/fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string problem =
      ikopt::fuzz::CheckGoalFile(std::string(reinterpret_cast<const char*>(data), size));
  if (!problem.empty()) {
    std::fprintf(stderr, "fuzz_goal_file: %s\n", problem.c_str());
    __builtin_trap();
  }
  return 0;
}
