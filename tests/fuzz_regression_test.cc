// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Replays every input the fuzzers ever crashed on (tests/data/fuzz_regressions/<target>/, one
// file per finding, kept forever) and the seed corpora (tests/fuzz/corpus/<target>/) through
// the same checks the fuzzers run (tests/fuzz/fuzz_targets.h): each must give a value or an
// error, never a crash, and the properties checked there must hold. Under the "asan" preset
// this is the sanitizer replay of every past finding.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "tests/fuzz/fuzz_targets.h"
#include "tests/support/test_support.h"

namespace ikopt {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> FilesIn(const fs::path& dir) {
  std::vector<fs::path> files;
  if (!fs::is_directory(dir)) return files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.is_regular_file() && entry.path().filename() != "README.md") {
      files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string ReadBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Replays the regressions and the corpus of one target; returns how many files were replayed.
int Replay(const std::string& target, const std::function<std::string(const std::string&)>& check) {
  int n = 0;
  for (const fs::path& dir : {fs::path(testing::DataPath("fuzz_regressions/" + target)),
                              fs::path(IKOPT_SOURCE_DIR) / "tests/fuzz/corpus" / target}) {
    for (const fs::path& file : FilesIn(dir)) {
      SCOPED_TRACE(file.string());
      EXPECT_EQ(check(ReadBytes(file)), "");
      ++n;
    }
  }
  return n;
}

TEST(FuzzRegression, UrdfInputsGiveAValueOrAnError) {
  EXPECT_GE(Replay("urdf", fuzz::CheckUrdf), 5);
}

TEST(FuzzRegression, BvhInputsGiveAValueOrAnError) { EXPECT_GE(Replay("bvh", fuzz::CheckBvh), 3); }

TEST(FuzzRegression, GoalFileInputsGiveAValueOrAnError) {
  EXPECT_GE(Replay("goal_file", fuzz::CheckGoalFile), 5);
}

}  // namespace
}  // namespace ikopt
