// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// The lecture's character-IK cases (examples/character/lecture_cases.h) on the CMU figure: each
// converges, meets every goal (residuals below tolerance, checked again by independent
// geometry), and writes its stick-figure SVG into the build tree (<build>/tests/character_cases/,
// to look at; the source tree may be read-only). The pictures in docs/img/ (docs/character.md)
// come from the program examples/character (scripts/docs-images), not from this test.
#include <gtest/gtest.h>

#include <filesystem>

#include "examples/character/lecture_cases.h"
#include "io/atomic_file.h"
#include "tests/support/test_support.h"

namespace ikopt::character {
namespace {

class LectureCasesTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!testing::MissingModels({kClip}).empty()) return;  // every test skips in SetUp()
    figure_ = new Figure(LoadFigure(
        testing::ModelPath(kClip), std::string(IKOPT_SOURCE_DIR) + "/data/limits/cmu_limits.json"));
  }
  static void TearDownTestSuite() { delete figure_; }
  void SetUp() override { IKOPT_SKIP_WITHOUT_MODELS(kClip); }
  static constexpr char kClip[] = "bvh_cmu/131_01.bvh";  // in the shared models folder

  static void Check(const CaseResult& c, int expected_solves) {
    ASSERT_EQ(static_cast<int>(c.results.size()), expected_solves) << c.name;
    for (const SolveResult& r : c.results) {
      EXPECT_TRUE(r.converged()) << c.name << ": " << SolveStatusName(r.status) << " " << r.message;
      EXPECT_LE(r.max_constraint_violation, 1e-9) << c.name;  // within the joint limits
      for (const TermReport& t : r.terms) {
        if (!t.preference) {
          EXPECT_TRUE(t.satisfied) << c.name << ": " << t.name;
        }
      }
    }
    EXPECT_FALSE(c.checks.empty());
    for (const CaseCheck& k : c.checks) {
      EXPECT_TRUE(k.ok()) << c.name << ": " << k.what << " = " << k.value << " > " << k.limit;
    }
    // The SVG: well-formed enough to count on, two poses per column.
    EXPECT_EQ(c.svg.rfind("<?xml", 0), 0u);
    EXPECT_NE(c.svg.find("</svg>"), std::string::npos);
    EXPECT_NE(c.svg.find("class=\"bone after\""), std::string::npos);
    EXPECT_NE(c.svg.find("class=\"bone before\""), std::string::npos);
    const std::filesystem::path dir =
        std::filesystem::path(IKOPT_BINARY_DIR) / "tests" / "character_cases";
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    ASSERT_FALSE(ec) << dir << ": " << ec.message();
    auto w = WriteFileAtomically((dir / ("character_" + c.name + ".svg")).string(), c.svg);
    EXPECT_TRUE(w.ok()) << w.error();
  }

  static Figure* figure_;
};
Figure* LectureCasesTest::figure_ = nullptr;

TEST_F(LectureCasesTest, Reach) { Check(Reach(*figure_), 1); }
TEST_F(LectureCasesTest, Vaulter) { Check(Vaulter(*figure_), 1); }
TEST_F(LectureCasesTest, Glass) { Check(Glass(*figure_), 5); }
TEST_F(LectureCasesTest, LegLength) { Check(LegLength(*figure_), 1); }

}  // namespace
}  // namespace ikopt::character
