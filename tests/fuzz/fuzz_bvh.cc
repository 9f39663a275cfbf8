// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// libFuzzer target for the BVH reader and writer; the checks are fuzz::CheckBvh
// (fuzz_targets.h).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "tests/fuzz/fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string problem =
      ikopt::fuzz::CheckBvh(std::string(reinterpret_cast<const char*>(data), size));
  if (!problem.empty()) {
    std::fprintf(stderr, "fuzz_bvh: %s\n", problem.c_str());
    __builtin_trap();
  }
  return 0;
}
