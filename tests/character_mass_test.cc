// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Mass estimates of BVH figures (character/figure_masses.h): the de Leva table on the CMU skeleton, the
// length fallback, and the massed skeleton being the same skeleton as MakeFigureSkeleton's.
#include <gtest/gtest.h>

#include <random>

#include "character/figure_masses.h"
#include "io/bvh.h"
#include "io/mass_table_file.h"
#include "skeleton/kinematics.h"
#include "tests/support/test_support.h"

namespace ikopt {
namespace {

Motion Cmu() {
  auto clip = ReadBvhFile(testing::ModelPath("bvh_cmu/131_01.bvh"), BvhReadOptions::Cmu());
  EXPECT_TRUE(clip.ok()) << clip.error();
  return clip.value();
}

// A three-joint chain with names the table does not know: root (zero-length bone) → a (bone 0.3
// m) → b (End Site 0.1 m).
Motion Unknown() {
  const std::string text =
      "HIERARCHY\nROOT root\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition "
      "Zrotation Yrotation Xrotation\n JOINT a\n {\n  OFFSET 0 0 0\n  CHANNELS 3 Zrotation "
      "Yrotation Xrotation\n  JOINT b\n  {\n   OFFSET 0 -0.3 0\n   CHANNELS 3 Zrotation Yrotation "
      "Xrotation\n   End Site\n   {\n    OFFSET 0 -0.1 0\n   }\n  }\n }\n}\nMOTION\nFrames: 1\n"
      "Frame Time: 0.01\n0 0 0 0 0 0 0 0 0 0 0 0\n";
  auto clip = ReadBvhString(text, "unknown.bvh");
  EXPECT_TRUE(clip.ok()) << clip.error();
  return clip.value();
}

TEST(BvhMass, CmuTableFractionsSumToOne) {
  double sum = 0.0;
  ASSERT_EQ(DefaultSegmentMassTable().size(), 31u);  // one row per CMU bone
  for (const SegmentMass& row : DefaultSegmentMassTable()) {
    EXPECT_GE(row.mass_fraction, 0.0) << row.joint;
    EXPECT_GE(row.com_fraction, 0.0) << row.joint;
    EXPECT_LE(row.com_fraction, 1.0) << row.joint;
    sum += row.mass_fraction;
  }
  EXPECT_NEAR(sum, 1.0, 1e-12);
}

TEST(BvhMass, CmuFigureUsesTheTableForEveryBone) {
  IKOPT_SKIP_WITHOUT_MODELS("bvh_cmu/131_01.bvh");
  const Motion clip = Cmu();
  FigureMassOptions opt;
  opt.total_mass_kg = 80.0;
  opt.table = DefaultSegmentMassTable();
  const std::vector<BoneMass> m = EstimateFigureMasses(clip, opt);
  ASSERT_EQ(static_cast<int>(m.size()), clip.num_joints());
  double total = 0.0;
  for (int i = 0; i < clip.num_joints(); ++i) {
    EXPECT_EQ(m[i].source, MassSource::kTable) << clip.joints[i].name;
    total += m[i].inertial.mass;
  }
  EXPECT_NEAR(total, 80.0, 1e-9);
  // Thigh: 14.16 % at 40.95 % of the way from the hip to the knee, in the hip's frame.
  const int hip = *clip.FindJoint("LeftHip");
  const int knee = *clip.FindJoint("LeftKnee");
  EXPECT_NEAR(m[hip].inertial.mass, 0.1416 * 80.0, 1e-12);
  EXPECT_TRUE(m[hip].inertial.p_LC.isApprox(0.4095 * clip.joints[knee].offset_m, 1e-12));
  EXPECT_EQ(m[hip].segment, "thigh");
  // The hand's bone ends at the fingers joint (the longer of lhand's two children).
  const int hand = *clip.FindJoint("lhand");
  const int fingers = *clip.FindJoint("LFingers");
  EXPECT_TRUE(m[hand].inertial.p_LC.isApprox(0.79 * clip.joints[fingers].offset_m, 1e-12));
  // Head and neck: on the Neck bone (Neck → Head), 0.8 of the way.
  const int neck = *clip.FindJoint("Neck");
  const int head = *clip.FindJoint("Head");
  EXPECT_TRUE(m[neck].inertial.p_LC.isApprox(0.8 * clip.joints[head].offset_m, 1e-12));
}

TEST(BvhMass, BoneVectorIsTheFarthestChildOrEndSite) {
  const Motion clip = Unknown();
  const std::vector<Eigen::Vector3d> b = BoneVectors(clip);
  EXPECT_TRUE(b[0].isZero());                                      // child a at the origin
  EXPECT_TRUE(b[1].isApprox(Eigen::Vector3d(0, -0.3, 0), 1e-15));  // child b
  EXPECT_TRUE(b[2].isApprox(Eigen::Vector3d(0, -0.1, 0), 1e-15));  // End Site
}

TEST(BvhMass, UnknownNamesFallBackToBoneLength) {
  const Motion clip = Unknown();
  FigureMassOptions opt;
  opt.total_mass_kg = 10.0;
  const std::vector<BoneMass> m = EstimateFigureMasses(clip, opt);
  // Bones 0, 0.3 and 0.1 m: masses 0, 7.5 and 2.5 kg at the bone midpoints.
  EXPECT_EQ(m[1].source, MassSource::kLengthFallback);
  EXPECT_NEAR(m[0].inertial.mass, 0.0, 1e-12);
  EXPECT_NEAR(m[1].inertial.mass, 7.5, 1e-12);
  EXPECT_NEAR(m[2].inertial.mass, 2.5, 1e-12);
  EXPECT_TRUE(m[1].inertial.p_LC.isApprox(Eigen::Vector3d(0, -0.15, 0), 1e-12));
}

TEST(BvhMass, MixedNamesShareWhatTheTableLeaves) {
  const Motion clip = Unknown();
  FigureMassOptions opt;
  opt.total_mass_kg = 10.0;
  opt.table = {{"a", 0.6, 0.5, "custom"}};
  const std::vector<BoneMass> m = EstimateFigureMasses(clip, opt);
  EXPECT_NEAR(m[1].inertial.mass, 6.0, 1e-12);  // the table row
  EXPECT_EQ(m[1].source, MassSource::kTable);
  // root (length 0) and b (0.1 m) share the remaining 40 % by length: b gets all of it.
  EXPECT_NEAR(m[0].inertial.mass, 0.0, 1e-12);
  EXPECT_NEAR(m[2].inertial.mass, 4.0, 1e-12);
}

TEST(BvhMass, EmptyTableDistributesByBoneLength) {
  const Motion clip = Unknown();
  FigureMassOptions opt;  // no table: every bone by its length
  opt.total_mass_kg = 4.0;
  const std::vector<BoneMass> m = EstimateFigureMasses(clip, opt);
  EXPECT_NEAR(m[1].inertial.mass, 3.0, 1e-12);
  EXPECT_NEAR(m[2].inertial.mass, 1.0, 1e-12);
  EXPECT_EQ(m[2].source, MassSource::kLengthFallback);
}

TEST(MassTableFile, ReadsRowsInOrderAndRejectsBadRowsNamingFileLineAndField) {
  const auto ok = ParseSegmentMassTable(
      "// a comment\n{\"comment\": \"test\", \"segments\": [\n"
      "  {\"joint\": \"a\", \"mass_fraction\": 0.25, \"com_fraction\": 0.5, \"segment\": \"s\"},\n"
      "  {\"joint\": \"b\", \"mass_fraction\": 0, \"com_fraction\": 1}]}\n",
      "m.json");
  ASSERT_TRUE(ok.ok()) << ok.error();
  ASSERT_EQ(ok->size(), 2u);
  EXPECT_EQ((*ok)[0].joint, "a");
  EXPECT_EQ((*ok)[0].mass_fraction, 0.25);
  EXPECT_EQ((*ok)[0].segment, "s");
  EXPECT_EQ((*ok)[1].com_fraction, 1.0);
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"{\"segments\": [\n{\"joint\": \"a\", \"mass_fraction\": 1.5, \"com_fraction\": 0}]}",
       "m.json:2: segments[0].mass_fraction: must be in [0, 1]"},
      {"{\"segments\": [\n{\"joint\": \"a\", \"mass_fraction\": 0.1,\n \"com_fraction\": -1}]}",
       "m.json:3: segments[0].com_fraction: must be in [0, 1]"},
      {"{\"segments\": [{\"joint\": \"a\", \"mass_fraction\": 0.1, \"com_fraction\": 0},\n"
       "{\"joint\": \"a\", \"mass_fraction\": 0.1, \"com_fraction\": 0}]}",
       "m.json:2: segments[1].joint: 'a' is listed twice"},
      {"{\"segments\": [{\"joint\": \"a\", \"mass_fraction\": 0.7, \"com_fraction\": 0},\n"
       "{\"joint\": \"b\", \"mass_fraction\": 0.7, \"com_fraction\": 0}]}",
       "m.json:1: segments: mass fractions sum to more than 1"},
      {"{\"segments\": [{\"joint\": \"a\", \"mass\": 0.1}]}", "m.json:1: segments[0]"},
      {"{\"rows\": []}", "m.json:1: rows: unknown key"},
  };
  for (const auto& [text, message] : bad) {
    const auto r = ParseSegmentMassTable(text, "m.json");
    ASSERT_FALSE(r.ok()) << text;
    EXPECT_EQ(r.error().rfind(message, 0), 0u) << r.error();
  }
  EXPECT_EQ(ReadSegmentMassTableFile("/nonexistent/m.json").error(),
            "/nonexistent/m.json: cannot open file");
}

TEST(BvhMass, BadOptionsNameTheField) {
  const Motion clip = Unknown();
  FigureMassOptions opt;
  opt.total_mass_kg = -1.0;
  EXPECT_THROW(
      {
        try {
          (void)EstimateFigureMasses(clip, opt);
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("total_mass_kg"), std::string::npos);
          throw;
        }
      },
      std::invalid_argument);
  opt = {};
  opt.table = {{"a", 0.7, 0.5, ""}, {"b", 0.7, 0.5, ""}};
  EXPECT_THROW((void)EstimateFigureMasses(clip, opt), std::invalid_argument);
  opt.table = {{"a", 0.2, 1.5, ""}};
  EXPECT_THROW((void)EstimateFigureMasses(clip, opt), std::invalid_argument);
  opt.table = {{"a", 0.2, 0.5, ""}, {"a", 0.2, 0.5, ""}};
  EXPECT_THROW((void)EstimateFigureMasses(clip, opt), std::invalid_argument);
}

TEST(BvhMass, MassedSkeletonIsTheBvhSkeletonWithMasses) {
  IKOPT_SKIP_WITHOUT_MODELS("bvh_cmu/131_01.bvh");
  const Motion clip = Cmu();
  const FigureSkeleton plain = MakeFigureSkeleton(clip);
  FigureMassOptions de_leva;
  de_leva.table = DefaultSegmentMassTable();
  const FigureSkeleton massed = MakeFigureSkeletonWithMasses(clip, de_leva);
  const Skeleton& a = *plain.skeleton;
  const Skeleton& b = *massed.skeleton;
  ASSERT_EQ(a.num_dofs(), b.num_dofs());
  ASSERT_EQ(a.num_frames(), b.num_frames());
  EXPECT_EQ(a.dof_names(), b.dof_names());
  EXPECT_EQ(plain.dof_of_channel, massed.dof_of_channel);
  EXPECT_EQ(plain.channel_of_dof, massed.channel_of_dof);
  EXPECT_EQ(a.TotalMass(), 0.0);
  EXPECT_NEAR(b.TotalMass(), 73.0, 1e-9);
  // Same forward kinematics of every frame at seeded random configurations.
  Kinematics ka(a), kb(b);
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd q = testing::RandomConfiguration(a, rng);
    ka.Update(q);
    kb.Update(q);
    for (int f = 0; f < a.num_frames(); ++f) {
      EXPECT_EQ(a.frame(FrameId{f}).name, b.frame(FrameId{f}).name);
      EXPECT_TRUE(ka.FramePose(FrameId{f}).isApprox(kb.FramePose(FrameId{f}), 1e-12));
    }
  }
  // The centre of mass of the clip's first frame (standing) lies between the hip joints and the
  // chest in height and over the feet horizontally (within 0.25 m of the point between them).
  kb.Update(massed.FrameConfiguration(clip, 0));
  const Eigen::Vector3d c = kb.CenterOfMass();
  const double hip_y = kb.FramePosition(b.GetFrame("LeftHip")).y();
  const double chest_y = kb.FramePosition(b.GetFrame("Chest2")).y();
  EXPECT_GT(c.y(), hip_y);
  EXPECT_LT(c.y(), chest_y);
  const Eigen::Vector3d feet = 0.5 * (kb.FramePosition(b.GetFrame("LeftAnkle")) +
                                      kb.FramePosition(b.GetFrame("RightAnkle")));
  EXPECT_LT(Eigen::Vector2d(c.x() - feet.x(), c.z() - feet.z()).norm(), 0.25);
}

}  // namespace
}  // namespace ikopt
