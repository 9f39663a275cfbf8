// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// CmuClipTest: a GoogleTest fixture base holding the shared CMU clip 131_01 (read with the CMU
// reader options) and data/limits/cmu_limits.json for it, read once per test suite. Every test
// of a suite derived from it skips (GTEST_SKIP, via IKOPT_SKIP_WITHOUT_MODELS) when the shared
// models folder lacks the clip.
//
// Thread-safety: GoogleTest runs a suite's tests on one thread; the clip and limits are shared
// read-only by its tests.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "character/figure_limits.h"
#include "character/motion.h"
#include "io/bvh.h"
#include "io/bvh_limits.h"
#include "tests/support/test_support.h"

namespace ikopt::testing {

class CmuClipTest : public ::testing::Test {
 protected:
  static constexpr char kClip[] = "bvh_cmu/131_01.bvh";  // in the shared models folder

  static void SetUpTestSuite() {
    if (!MissingModels({kClip}).empty()) return;  // every test skips in SetUp()
    auto c = ReadBvhFile(ModelPath(kClip), BvhReadOptions::Cmu());
    ASSERT_TRUE(c.ok()) << c.error();
    clip_ = new Motion(c.value());
    auto l = ReadBvhLimitsFile(std::string(IKOPT_SOURCE_DIR) + "/data/limits/cmu_limits.json",
                               *clip_);
    ASSERT_TRUE(l.ok()) << l.error();
    limits_ = new FigureLimits(l.value());
  }
  static void TearDownTestSuite() {
    delete clip_;
    delete limits_;
    clip_ = nullptr;
    limits_ = nullptr;
  }
  void SetUp() override { IKOPT_SKIP_WITHOUT_MODELS(kClip); }

  static inline Motion* clip_ = nullptr;
  static inline FigureLimits* limits_ = nullptr;
};

}  // namespace ikopt::testing
