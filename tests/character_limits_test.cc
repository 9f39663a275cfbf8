// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Joint-limit files for BVH figures (io/bvh_limits.h) and the shipped CMU set
// (data/limits/cmu_limits.json).
#include <gtest/gtest.h>

#include <cmath>

#include "io/bvh.h"
#include "io/bvh_limits.h"
#include "tests/support/test_support.h"

namespace ikopt {
namespace {

std::string CmuLimitsPath() {
  return std::string(IKOPT_SOURCE_DIR) + "/data/limits/cmu_limits.json";
}

class CmuLimitsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    IKOPT_SKIP_WITHOUT_MODELS("bvh_cmu/131_01.bvh");
    auto c = ReadBvhFile(testing::ModelPath("bvh_cmu/131_01.bvh"), BvhReadOptions::Cmu());
    ASSERT_TRUE(c.ok()) << c.error();
    clip_ = c.value();
  }
  // Parses `text` and returns the error (empty if it parsed).
  std::string ErrorOf(const std::string& text) const {
    auto r = ParseBvhLimits(text, "lim.json", clip_);
    return r.ok() ? "" : r.error();
  }
  Motion clip_;
};

TEST_F(CmuLimitsTest, ShippedFileParsesAndIsPlausible) {
  auto lim = ReadBvhLimitsFile(CmuLimitsPath(), clip_);
  ASSERT_TRUE(lim.ok()) << lim.error();
  EXPECT_FALSE(lim->comment.empty());
  EXPECT_GT(lim->limits.size(), 60u);
  bool knee = false;
  for (const ChannelLimit& l : lim->limits) {
    EXPECT_LT(l.lower, l.upper) << l.joint;
    EXPECT_NE(l.joint, "Hips") << "the floating root has no limits";
    // No joint rotates more than a full turn either way.
    EXPECT_GE(l.lower, -M_PI - 1e-12) << l.joint;
    EXPECT_LE(l.upper, M_PI + 1e-12) << l.joint;
    if (l.joint == "LeftKnee" && l.channel == MotionChannel::kXrotation) {
      knee = true;
      EXPECT_NEAR(l.upper, 155.0 * M_PI / 180.0, 1e-12);  // degrees in the file, radians here
      EXPECT_NEAR(l.lower, -10.0 * M_PI / 180.0, 1e-12);
    }
  }
  EXPECT_TRUE(knee);
}

TEST_F(CmuLimitsTest, ShippedLimitsContainTheWholeClip) {
  auto lim = ReadBvhLimitsFile(CmuLimitsPath(), clip_);
  ASSERT_TRUE(lim.ok()) << lim.error();
  for (const ChannelLimit& l : lim->limits) {
    const MotionJoint& j = clip_.joints[*clip_.FindJoint(l.joint)];
    for (size_t k = 0; k < j.channels.size(); ++k) {
      if (j.channels[k] != l.channel) continue;
      const auto col = clip_.values.col(j.first_channel + static_cast<int>(k));
      EXPECT_GE(col.minCoeff(), l.lower) << l.joint << " " << MotionChannelName(l.channel);
      EXPECT_LE(col.maxCoeff(), l.upper) << l.joint << " " << MotionChannelName(l.channel);
    }
  }
}

TEST_F(CmuLimitsTest, AppliedAsBoundsOnTheChannelDofs) {
  auto lim = ParseBvhLimits(
      "{\"LeftKnee\": {\"Xrotation\": [-5, 150]}, \"Hips\": {\"Yposition\": [0.3, null]}}",
      "lim.json", clip_);
  ASSERT_TRUE(lim.ok()) << lim.error();
  const FigureSkeleton bvh = MakeFigureSkeleton(clip_);
  JointBounds bounds(*bvh.skeleton);
  ApplyFigureLimits(*lim, bvh, &bounds);
  const int knee = bvh.skeleton->GetDof("LeftKnee_Xrotation");
  EXPECT_NEAR(bounds.lower()[knee], -5.0 * M_PI / 180.0, 1e-15);
  EXPECT_NEAR(bounds.upper()[knee], 150.0 * M_PI / 180.0, 1e-15);
  const int y = bvh.skeleton->GetDof("Hips_Yposition");
  EXPECT_EQ(bounds.lower()[y], 0.3);  // metres, not converted
  EXPECT_TRUE(std::isinf(bounds.upper()[y]));
  const int other = bvh.skeleton->GetDof("LeftKnee_Zrotation");
  EXPECT_TRUE(std::isinf(bounds.lower()[other]));
}

TEST_F(CmuLimitsTest, UnknownJointNamesFileLineAndKey) {
  const std::string e =
      ErrorOf("{\n  \"comment\": \"x\",\n  \"LeftKnie\": {\"Xrotation\": [0, 1]}\n}");
  EXPECT_EQ(e, "lim.json:3: LeftKnie: no joint of that name in the BVH");
}

TEST_F(CmuLimitsTest, UnknownChannelNamesFileLineAndKey) {
  const std::string e = ErrorOf("{\n  \"LeftKnee\": {\n    \"Xrot\": [0, 1]\n  }\n}");
  EXPECT_NE(e.find("lim.json:3: LeftKnee.Xrot: unknown channel 'Xrot'"), std::string::npos) << e;
}

TEST_F(CmuLimitsTest, ChannelTheJointLacks) {
  const std::string e = ErrorOf("{\"LeftKnee\": {\"Xposition\": [0, 1]}}");
  EXPECT_NE(e.find("LeftKnee.Xposition: joint 'LeftKnee' has no channel Xposition (its "
                   "channels: Zrotation Yrotation Xrotation)"),
            std::string::npos)
      << e;
}

TEST_F(CmuLimitsTest, BadValues) {
  EXPECT_NE(ErrorOf("{\"LeftKnee\": {\"Xrotation\": [10, 0]}}").find("lower > upper"),
            std::string::npos);
  EXPECT_NE(ErrorOf("{\"LeftKnee\": {\"Xrotation\": 5}}").find("expected [lower, upper]"),
            std::string::npos);
  EXPECT_NE(ErrorOf("{\"LeftKnee\": {\"Xrotation\": [0, \"a\"]}}").find("in degrees"),
            std::string::npos);
  EXPECT_NE(ErrorOf("{\"LeftKnee\": [0, 1]}").find("expected an object"), std::string::npos);
  EXPECT_NE(ErrorOf("{\"comment\": 3}").find("comment"), std::string::npos);
  const std::string syntax = ErrorOf("{\n\"LeftKnee\": {\"Xrotation\": [0, 1]\n}");
  EXPECT_EQ(syntax.rfind("lim.json:3: invalid JSON at column 2: ", 0), 0u) << syntax;
  auto missing = ReadBvhLimitsFile("/nonexistent/limits.json", clip_);
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error(), "/nonexistent/limits.json: cannot open file");
}

}  // namespace
}  // namespace ikopt
