// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// BVH reader/writer and the conversion to a Skeleton: the CMU file parses, round-trips and gives
// a plausible human; FK through Skeleton + Kinematics matches an independent per-joint matrix FK
// computed straight from the file text; malformed inputs give errors naming the line.
#include "io/bvh.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <random>

#include "character/figure.h"
#include "skeleton/kinematics.h"
#include "tests/support/test_support.h"

namespace ikopt {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string CmuPath() { return testing::ModelPath("bvh_cmu/131_01.bvh"); }

Motion LoadCmu() {
  auto clip = ReadBvhFile(CmuPath(), BvhReadOptions::Cmu());
  EXPECT_TRUE(clip.ok()) << clip.error();
  return std::move(clip).value();
}

// ---- an independent BVH FK, straight from the file text (file units, degrees) ----------------

struct RawJoint {
  std::string name;
  int parent = -1;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  std::vector<std::string> channels;
  bool end_site = false;
};
struct RawBvh {
  std::vector<RawJoint> nodes;  // joints and end sites, file order
  std::vector<std::vector<double>> frames;
};

// A deliberately naive reader for well-formed files (istringstream tokens, recursion-free stack).
RawBvh ReadRaw(const std::string& path) {
  std::ifstream in(path);
  std::string tok;
  RawBvh raw;
  std::vector<int> stack;
  int pending = -1;
  while (in >> tok) {
    if (tok == "ROOT" || tok == "JOINT" || tok == "End") {
      RawJoint j;
      in >> j.name;  // "Site" for End Site
      j.end_site = tok == "End";
      j.parent = stack.empty() ? -1 : stack.back();
      if (j.end_site) j.name = raw.nodes[j.parent].name + "_end";
      raw.nodes.push_back(j);
      pending = static_cast<int>(raw.nodes.size()) - 1;
    } else if (tok == "{") {
      stack.push_back(pending);
    } else if (tok == "}") {
      stack.pop_back();
    } else if (tok == "OFFSET") {
      RawJoint& j = raw.nodes[stack.back()];
      in >> j.offset.x() >> j.offset.y() >> j.offset.z();
    } else if (tok == "CHANNELS") {
      int n;
      in >> n;
      for (int k = 0; k < n; ++k) {
        in >> tok;
        raw.nodes[stack.back()].channels.push_back(tok);
      }
    } else if (tok == "MOTION") {
      break;
    }
  }
  int frames;
  double dt;
  in >> tok >> frames >> tok >> tok >> dt;  // Frames: N  Frame Time: dt
  size_t nc = 0;
  for (const RawJoint& j : raw.nodes) nc += j.channels.size();
  for (int f = 0; f < frames; ++f) {
    std::vector<double> v(nc);
    for (double& x : v) in >> x;
    raw.frames.push_back(v);
  }
  return raw;
}

// World pose (file units) of every node at frame f: M = M_parent T(offset + t) R_c1 R_c2 ...
std::vector<Eigen::Matrix4d> RawForward(const RawBvh& raw, int f) {
  std::vector<Eigen::Matrix4d> M(raw.nodes.size());
  size_t c = 0;
  for (size_t i = 0; i < raw.nodes.size(); ++i) {
    const RawJoint& j = raw.nodes[i];
    Eigen::Vector3d t = j.offset;
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    for (const std::string& ch : j.channels) {
      const double v = raw.frames[f][c++];
      const int axis = ch[0] - 'X';
      if (ch.substr(1) == "position") {
        t[axis] += v;
      } else {
        R = R * Eigen::AngleAxisd(v * kPi / 180.0, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
      }
    }
    Eigen::Matrix4d local = Eigen::Matrix4d::Identity();
    local.topLeftCorner<3, 3>() = R;
    local.topRightCorner<3, 1>() = t;
    M[i] = j.parent < 0 ? local : Eigen::Matrix4d(M[j.parent] * local);
  }
  return M;
}

// ---- the CMU file ----------------------------------------------------------------------------

TEST(Bvh, CmuFileParsesWithExpectedCounts) {
  IKOPT_SKIP_WITHOUT_MODELS("bvh_cmu/131_01.bvh");
  const Motion clip = LoadCmu();
  EXPECT_EQ(clip.num_joints(), 31);
  EXPECT_EQ(clip.num_channels(), 96);
  EXPECT_EQ(clip.num_frames(), 994);
  EXPECT_EQ(clip.values.cols(), 96);
  EXPECT_DOUBLE_EQ(clip.frame_time, 0.0083333);
  EXPECT_DOUBLE_EQ(clip.length_scale, kCmuLengthScale);
  EXPECT_NEAR(kCmuLengthScale, 0.0564444, 1e-7);

  const MotionJoint& hips = clip.joints[0];
  EXPECT_EQ(hips.name, "Hips");
  EXPECT_EQ(hips.parent, -1);
  const std::vector<MotionChannel> hips_channels = {MotionChannel::kXposition, MotionChannel::kYposition,
                                                 MotionChannel::kZposition, MotionChannel::kZrotation,
                                                 MotionChannel::kYrotation, MotionChannel::kXrotation};
  EXPECT_EQ(hips.channels, hips_channels);
  // First values of frame 0: "5.2300 16.9002 -33.8986 -5.4029 ..."
  EXPECT_NEAR(clip.values(0, 0), 5.23 * kCmuLengthScale, 1e-15);
  EXPECT_NEAR(clip.values(0, 1), 16.9002 * kCmuLengthScale, 1e-15);
  EXPECT_NEAR(clip.values(0, 3), -5.4029 * kPi / 180.0, 1e-15);

  const auto knee = clip.FindJoint("LeftKnee");
  ASSERT_TRUE(knee);
  const MotionJoint& k = clip.joints[*knee];
  EXPECT_EQ(clip.joints[k.parent].name, "LeftHip");
  // OFFSET 2.49329 -6.85026 0 in the file, times the CMU unit.
  EXPECT_TRUE(k.offset_m.isApprox(Eigen::Vector3d(2.49329, -6.85026, 0.0) * kCmuLengthScale, 1e-15));
  const auto shoulder = clip.FindJoint("LeftShoulder");
  ASSERT_TRUE(shoulder);
  const std::vector<MotionChannel> zxy = {MotionChannel::kZrotation, MotionChannel::kXrotation,
                                       MotionChannel::kYrotation};
  EXPECT_EQ(clip.joints[*shoulder].channels, zxy);

  int end_sites = 0, channels = 0;
  for (const MotionJoint& j : clip.joints) {
    end_sites += j.end_m.has_value();
    EXPECT_EQ(j.first_channel, channels) << j.name;
    channels += static_cast<int>(j.channels.size());
  }
  EXPECT_EQ(end_sites, 7);  // two toes, head, two fingers, two thumbs
  EXPECT_TRUE(clip.joints[*clip.FindJoint("Head")].end_m.has_value());
  EXPECT_FALSE(clip.joints[*clip.FindJoint("LeftKnee")].end_m.has_value());
}

TEST(Bvh, ReadWriteReadGivesTheSameClip) {
  IKOPT_SKIP_WITHOUT_MODELS("bvh_cmu/131_01.bvh");
  const Motion a = LoadCmu();
  const std::string text = WriteBvhString(a);
  const auto b_or = ReadBvhString(text, "written.bvh", BvhReadOptions::Cmu());
  ASSERT_TRUE(b_or.ok()) << b_or.error();
  const Motion& b = *b_or;
  ASSERT_EQ(b.num_joints(), a.num_joints());
  for (int i = 0; i < a.num_joints(); ++i) {
    SCOPED_TRACE(a.joints[i].name);
    EXPECT_EQ(b.joints[i].name, a.joints[i].name);
    EXPECT_EQ(b.joints[i].parent, a.joints[i].parent);
    EXPECT_EQ(b.joints[i].channels, a.joints[i].channels);
    EXPECT_EQ(b.joints[i].first_channel, a.joints[i].first_channel);
    EXPECT_LT((b.joints[i].offset_m - a.joints[i].offset_m).cwiseAbs().maxCoeff(), 1e-12);
    ASSERT_EQ(b.joints[i].end_m.has_value(), a.joints[i].end_m.has_value());
    if (a.joints[i].end_m) {
      EXPECT_LT((*b.joints[i].end_m - *a.joints[i].end_m).cwiseAbs().maxCoeff(), 1e-12);
    }
  }
  EXPECT_DOUBLE_EQ(b.frame_time, a.frame_time);
  ASSERT_EQ(b.values.rows(), a.values.rows());
  ASSERT_EQ(b.values.cols(), a.values.cols());
  EXPECT_LT((b.values - a.values).cwiseAbs().maxCoeff(), 1e-9);
  // Values are written as in the source ("5.23", not "5.2299999999999995").
  EXPECT_NE(text.find("\n5.23 16.9002 -33.8986 -5.4029 "), std::string::npos);
  // Writing again is a fixed point.
  EXPECT_EQ(WriteBvhString(b), text);

  // Through a file, as another program would see it.
  const std::string path =
      (std::filesystem::temp_directory_path() / "ikopt_bvh_test_roundtrip.bvh").string();
  const auto written = WriteBvhFile(a, path);
  ASSERT_TRUE(written.ok()) << written.error();
  const auto c = ReadBvhFile(path, BvhReadOptions::Cmu());
  ASSERT_TRUE(c.ok()) << c.error();
  EXPECT_LT((c->values - a.values).cwiseAbs().maxCoeff(), 1e-9);
  std::filesystem::remove(path);
}

TEST(Bvh, SkeletonMapsChannelsToDofs) {
  IKOPT_SKIP_WITHOUT_MODELS("bvh_cmu/131_01.bvh");
  const Motion clip = LoadCmu();
  const FigureSkeleton bs = MakeFigureSkeleton(clip);
  const Skeleton& sk = *bs.skeleton;
  EXPECT_EQ(sk.num_dofs(), 96);
  EXPECT_EQ(sk.num_joints(), 31);
  ASSERT_EQ(bs.dof_of_channel.size(), 96u);
  ASSERT_EQ(bs.channel_of_dof.size(), 96u);
  for (int c = 0; c < 96; ++c) EXPECT_EQ(bs.channel_of_dof[bs.dof_of_channel[c]], c);
  for (const MotionJoint& j : clip.joints) {
    for (size_t k = 0; k < j.channels.size(); ++k) {
      const int dof = bs.dof_of_channel[j.first_channel + k];
      EXPECT_EQ(sk.dof_name(dof), j.name + "_" + MotionChannelName(j.channels[k]));
      EXPECT_EQ(sk.dof_is_translation(dof), IsPositionChannel(j.channels[k]));
      EXPECT_EQ(sk.lower_limits()[dof], -std::numeric_limits<double>::infinity());
    }
  }
  EXPECT_EQ(sk.joint(sk.GetJoint("Hips")).type, JointType::kFloating);
  EXPECT_EQ(sk.joint(sk.GetJoint("LeftShoulder")).type, JointType::kBall);
  EXPECT_TRUE(sk.FindFrame("Head_end"));
  EXPECT_TRUE(sk.FindFrame("LeftToe_end"));
  EXPECT_TRUE(sk.FindFrame("world"));

  // θ of a frame, and back.
  Motion edited = clip;
  Eigen::VectorXd q = bs.FrameConfiguration(clip, 7);
  EXPECT_EQ(q[sk.GetDof("Hips_Xposition")], clip.values(7, 0));
  EXPECT_EQ(q[sk.GetDof("Hips_Xrotation")], clip.values(7, 5));
  q[sk.GetDof("LeftKnee_Xrotation")] = 0.25;
  bs.SetFrameConfiguration(q, 7, &edited);
  const int knee = *clip.FindJoint("LeftKnee");
  EXPECT_EQ(edited.values(7, clip.joints[knee].first_channel + 2), 0.25);  // Z Y X: X is third
  EXPECT_EQ(bs.FrameConfiguration(edited, 7), q);
  EXPECT_EQ(edited.values.row(6), clip.values.row(6));
  EXPECT_THROW(bs.FrameConfiguration(clip, 994), std::invalid_argument);
  EXPECT_THROW(bs.FrameConfiguration(clip, -1), std::invalid_argument);
  EXPECT_THROW(bs.SetFrameConfiguration(Eigen::VectorXd::Zero(3), 0, &edited),
               std::invalid_argument);
  EXPECT_THROW(bs.SetFrameConfiguration(q, 0, nullptr), std::invalid_argument);
}

TEST(Bvh, FirstFrameIsAPlausibleHuman) {
  IKOPT_SKIP_WITHOUT_MODELS("bvh_cmu/131_01.bvh");
  const Motion clip = LoadCmu();
  const FigureSkeleton bs = MakeFigureSkeleton(clip);
  const Skeleton& sk = *bs.skeleton;
  Kinematics kin(sk);
  kin.Update(bs.FrameConfiguration(clip, 0));
  // CMU files are Y-up.
  double lowest = std::numeric_limits<double>::infinity();
  for (int f = 0; f < sk.num_frames(); ++f) {
    if (sk.frame(FrameId{f}).name == "world") continue;
    lowest = std::min(lowest, kin.FramePosition(FrameId{f}).y());
  }
  auto height = [&](const std::string& frame) { return kin.FramePosition(sk.GetFrame(frame)).y(); };
  auto foot = [&](const std::string& side) {
    return std::min({height(side + "Ankle"), height(side + "Toe"), height(side + "Toe_end")});
  };
  const double left_foot = foot("Left"), right_foot = foot("Right");
  const double lower_foot = std::min(left_foot, right_foot);
  const double head = height("Head_end");
  EXPECT_GT(head - lower_foot, 1.4);
  EXPECT_LT(head - lower_foot, 2.0);
  // The lowest point of the whole figure is a foot, near the floor (y = 0 in CMU files), and at
  // the start of the clip both feet are on the ground (the left toes are lifted ~5 cm).
  EXPECT_EQ(lower_foot, lowest);
  EXPECT_LT(std::abs(lowest), 0.1);
  EXPECT_LT(left_foot - lowest, 0.08);
  EXPECT_LT(right_foot - lowest, 0.08);
  // The hips are about half-way up.
  const double hips = height("Hips") - lower_foot;
  EXPECT_GT(hips, 0.7);
  EXPECT_LT(hips, 1.2);
  std::cout << "frame 0: head " << head - lower_foot << " m above the lower foot, hips " << hips
            << " m; feet " << left_foot - lowest << ", " << right_foot - lowest
            << " m above the lowest point\n";
}

TEST(Bvh, SkeletonFkMatchesIndependentBvhFk) {
  IKOPT_SKIP_WITHOUT_MODELS("bvh_cmu/131_01.bvh");
  const Motion clip = LoadCmu();
  const FigureSkeleton bs = MakeFigureSkeleton(clip);
  const Skeleton& sk = *bs.skeleton;
  Kinematics kin(sk);
  const RawBvh raw = ReadRaw(CmuPath());
  ASSERT_EQ(raw.frames.size(), 994u);
  double worst_p = 0.0, worst_r = 0.0;
  int compared = 0;
  for (int f : {0, 1, 250, 517, 993}) {
    kin.Update(bs.FrameConfiguration(clip, f));
    const std::vector<Eigen::Matrix4d> M = RawForward(raw, f);
    for (size_t i = 0; i < raw.nodes.size(); ++i) {
      const FrameId id = sk.GetFrame(raw.nodes[i].name);
      const Eigen::Vector3d p_ref = M[i].topRightCorner<3, 1>() * kCmuLengthScale;
      worst_p = std::max(worst_p, (kin.FramePosition(id) - p_ref).norm());
      const Eigen::Matrix3d R_ref = M[i].topLeftCorner<3, 3>();
      worst_r = std::max(worst_r, (kin.FrameRotation(id) - R_ref).cwiseAbs().maxCoeff());
      ++compared;
    }
  }
  EXPECT_EQ(compared, 5 * (31 + 7));
  EXPECT_LT(worst_p, 1e-12);
  EXPECT_LT(worst_r, 1e-12);
}

// ---- semantics on small files ----------------------------------------------------------------

TEST(Bvh, PositionChannelsActAlongParentAxesWhateverTheirPlace) {
  // A's channels list a rotation before a position: the position still moves A's origin along
  // the world axes (offset + translation), and the rotation turns B's offset.
  const std::string text =
      "HIERARCHY\n"
      "ROOT A\n{\n OFFSET 1 0 0\n CHANNELS 3 Zrotation Xposition Yrotation\n"
      " JOINT B\n {\n  OFFSET 1 0 0\n  CHANNELS 1 Zrotation\n"
      "  End Site\n  {\n   OFFSET 0 2 0\n  }\n }\n}\n"
      "MOTION\nFrames: 1\nFrame Time: 0.04\n90 2 0 -90\n";
  const auto clip = ReadBvhString(text, "small.bvh");
  ASSERT_TRUE(clip.ok()) << clip.error();
  const FigureSkeleton bs = MakeFigureSkeleton(*clip);
  const Skeleton& sk = *bs.skeleton;
  EXPECT_EQ(sk.joint(sk.GetJoint("A")).type, JointType::kChannels);
  EXPECT_EQ(sk.joint(sk.GetJoint("B")).type, JointType::kChannels);
  Kinematics kin(sk);
  kin.Update(bs.FrameConfiguration(*clip, 0));
  EXPECT_LT((kin.FramePosition(sk.GetFrame("A")) - Eigen::Vector3d(3, 0, 0)).norm(), 1e-15);
  EXPECT_LT((kin.FramePosition(sk.GetFrame("B")) - Eigen::Vector3d(3, 1, 0)).norm(), 1e-15);
  // B: Rz(90) Rz(-90) = I, so its End Site is 2 up in world y.
  EXPECT_LT((kin.FramePosition(sk.GetFrame("B_end")) - Eigen::Vector3d(3, 3, 0)).norm(), 1e-15);
  // The channel map: A's Xposition (channel 1) comes first among A's DOF.
  EXPECT_EQ(sk.dof_name(bs.dof_of_channel[1]), "A_Xposition");
  EXPECT_EQ(bs.dof_of_channel[1], 0);
  // Writing keeps the file's channel order.
  EXPECT_NE(WriteBvhString(*clip).find("CHANNELS 3 Zrotation Xposition Yrotation"),
            std::string::npos);
}

TEST(Bvh, RotationChannelsComposeIntrinsicallyInListedOrder) {
  // "Xrotation Yrotation": R = Rx(90) Ry(90). Child offset (0, 0, 1) goes to R (0,0,1).
  const std::string text =
      "HIERARCHY\nROOT A\n{\n\tOFFSET 0 0 0\n\tCHANNELS 2 Xrotation Yrotation\n"
      "\tEnd Site\n\t{\n\t\tOFFSET 0 0 1\n\t}\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n90 90\n";
  const auto clip = ReadBvhString(text, "xy.bvh", BvhReadOptions{0.5});
  ASSERT_TRUE(clip.ok()) << clip.error();
  const FigureSkeleton bs = MakeFigureSkeleton(*clip);
  Kinematics kin(*bs.skeleton);
  kin.Update(bs.FrameConfiguration(*clip, 0));
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX()) *
                             Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY()))
                                .toRotationMatrix();
  const Eigen::Vector3d expected = R * Eigen::Vector3d(0, 0, 0.5);  // scale 0.5
  EXPECT_LT((kin.FramePosition(bs.skeleton->GetFrame("A_end")) - expected).norm(), 1e-15);
  // Rx(90) Ry(90) (0,0,1) = Rx(90) (1,0,0) = (1,0,0): distinguishes the order from Ry Rx.
  EXPECT_LT((expected - Eigen::Vector3d(0.5, 0, 0)).norm(), 1e-15);
}

TEST(Bvh, AcceptsLayoutVariants) {
  // CRLF, braces on the keyword line, no CHANNELS on a joint, lower-case channel names,
  // "+1", ".5", exponents, zero frames, two roots.
  const std::string text =
      "HIERARCHY\r\nROOT A {\r\n OFFSET +1 .5 2e-1\r\n CHANNELS 2 xposition zrotation\r\n"
      " JOINT Fixed Joint {\r\n  OFFSET 0 1 0\r\n  End Site {\r\n OFFSET 0 1 0 }\r\n }\r\n}\r\n"
      "ROOT C\r\n{\r\n OFFSET 0 0 0\r\n CHANNELS 1 Yrotation\r\n}\r\n"
      "MOTION\r\nFrames: 2\r\nFrame Time: 0.5\r\n1 2 3\r\n\r\n4 5 6\r\n\r\n";
  const auto clip = ReadBvhString(text, "variants.bvh");
  ASSERT_TRUE(clip.ok()) << clip.error();
  EXPECT_EQ(clip->num_joints(), 3);
  EXPECT_EQ(clip->joints[1].name, "Fixed Joint");
  EXPECT_TRUE(clip->joints[1].channels.empty());
  EXPECT_EQ(clip->joints[1].first_channel, 2);
  EXPECT_EQ(clip->joints[2].parent, -1);
  EXPECT_EQ(clip->joints[0].offset_m, Eigen::Vector3d(1, 0.5, 0.2));
  EXPECT_EQ(clip->num_frames(), 2);
  EXPECT_DOUBLE_EQ(clip->values(1, 2), 6 * kPi / 180);
  const FigureSkeleton bs = MakeFigureSkeleton(*clip);
  EXPECT_EQ(bs.skeleton->joint(bs.skeleton->GetJoint("Fixed Joint")).type, JointType::kFixed);
  const auto again = ReadBvhString(WriteBvhString(*clip), "again.bvh");
  ASSERT_TRUE(again.ok()) << again.error();
  EXPECT_EQ(again->num_joints(), 3);
  EXPECT_LT((again->values - clip->values).cwiseAbs().maxCoeff(), 1e-12);

  const std::string no_frames =
      "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n}\nMOTION\nFrames: 0\n"
      "Frame Time: 0.1\n";
  const auto empty = ReadBvhString(no_frames, "empty.bvh");
  ASSERT_TRUE(empty.ok()) << empty.error();
  EXPECT_EQ(empty->num_frames(), 0);
  EXPECT_EQ(empty->values.cols(), 1);
}

TEST(Bvh, DeepButLegalHierarchyBuildsWithoutRecursion) {
  std::string text = "HIERARCHY\n";
  const int depth = 1000;
  for (int i = 0; i < depth; ++i) {
    text += (i == 0 ? "ROOT j" : "JOINT j") + std::to_string(i) +
            "\n{\nOFFSET 0 0.001 0\nCHANNELS 1 Zrotation\n";
  }
  for (int i = 0; i < depth; ++i) text += "}\n";
  text += "MOTION\nFrames: 1\nFrame Time: 0.1\n";
  for (int i = 0; i < depth; ++i) text += "0 ";
  text += "\n";
  const auto clip = ReadBvhString(text, "deep.bvh");
  ASSERT_TRUE(clip.ok()) << clip.error();
  EXPECT_EQ(clip->num_joints(), depth);
  const FigureSkeleton bs = MakeFigureSkeleton(*clip);
  Kinematics kin(*bs.skeleton);
  kin.Update(bs.FrameConfiguration(*clip, 0));
  EXPECT_NEAR(kin.FramePosition(bs.skeleton->GetFrame("j999")).y(), 1.0, 1e-9);
  EXPECT_FALSE(WriteBvhString(*clip).empty());
}

// ---- errors ------------------------------------------------------------------------------------

// A valid two-joint file; tests break one thing in it.
std::string SmallFile(const std::string& frames = "1 2 3 4\n5 6 7 8\n",
                      const std::string& count = "2") {
  return "HIERARCHY\n"                                   // 1
         "ROOT Hips\n"                                   // 2
         "{\n"                                           // 3
         "  OFFSET 0 0 0\n"                              // 4
         "  CHANNELS 3 Xposition Yposition Zrotation\n"  // 5
         "  JOINT Knee\n"                                // 6
         "  {\n"                                         // 7
         "    OFFSET 0 -1 0\n"                           // 8
         "    CHANNELS 1 Xrotation\n"                    // 9
         "    End Site\n"                                // 10
         "    {\n"                                       // 11
         "      OFFSET 0 -1 0\n"                         // 12
         "    }\n"                                       // 13
         "  }\n"                                         // 14
         "}\n"                                           // 15
         "MOTION\n"                                      // 16
         "Frames: " +
         count +
         "\n"                      // 17
         "Frame Time: 0.033333\n"  // 18
         + frames;                 // 19, 20, ...
}

std::string ErrorOf(const std::string& text, const BvhReadOptions& options = {}) {
  const auto clip = ReadBvhString(text, "bad.bvh", options);
  EXPECT_FALSE(clip.ok()) << "accepted:\n" << text;
  return clip.ok() ? std::string() : clip.error();
}

#define EXPECT_ERROR(text, where, words)                \
  do {                                                  \
    const std::string e_ = ErrorOf(text);               \
    EXPECT_EQ(e_.rfind(where, 0), 0u) << e_;            \
    EXPECT_NE(e_.find(words), std::string::npos) << e_; \
  } while (0)

TEST(BvhErrors, SmallFileIsValid) {
  const auto clip = ReadBvhString(SmallFile(), "ok.bvh");
  ASSERT_TRUE(clip.ok()) << clip.error();
  EXPECT_EQ(clip->num_frames(), 2);
  EXPECT_EQ(clip->num_channels(), 4);
}

TEST(BvhErrors, WrongChannelCountOnAFrameLineNamesTheLine) {
  EXPECT_ERROR(SmallFile("1 2 3 4\n5 6 7\n"),
               "bad.bvh:20: ", "frame 1: expected 4 values, found 3");
  EXPECT_ERROR(SmallFile("1 2 3 4 5\n5 6 7 8\n"), "bad.bvh:19: ", "expected 4 values, found 5");
}

TEST(BvhErrors, NonNumericValueNamesTheLineAndChannel) {
  EXPECT_ERROR(SmallFile("1 2 3 4\n5 6 seven 8\n"), "bad.bvh:20: ", "'seven' is not a number");
  EXPECT_ERROR(SmallFile("1 2 3 4\n5 6 seven 8\n"), "bad.bvh:20: ", "Hips");
  EXPECT_ERROR(SmallFile("1 2 3 0x10\n5 6 7 8\n"), "bad.bvh:19: ", "is not a number");
  EXPECT_ERROR(SmallFile("1 2 3 4,5\n5 6 7 8\n"), "bad.bvh:19: ", "is not a number");
}

TEST(BvhErrors, NanAndInfAreRejected) {
  EXPECT_ERROR(SmallFile("1 2 nan 4\n5 6 7 8\n"), "bad.bvh:19: ", "NaN or infinite");
  EXPECT_ERROR(SmallFile("1 2 3 4\n5 -inf 7 8\n"), "bad.bvh:20: ", "NaN or infinite");
  EXPECT_ERROR(SmallFile("1 2 3 4\n5 1e999 7 8\n"), "bad.bvh:20: ", "out of range");
  std::string text = SmallFile();
  text.replace(text.find("OFFSET 0 -1 0"), 13, "OFFSET 0 NaN 0");
  EXPECT_ERROR(text, "bad.bvh:8: ", "NaN or infinite");
}

TEST(BvhErrors, MissingMotionIsReported) {
  std::string text = SmallFile();
  text = text.substr(0, text.find("MOTION"));
  EXPECT_ERROR(text, "bad.bvh:16: ", "missing MOTION");
  std::string no_keyword = SmallFile();
  no_keyword.erase(no_keyword.find("MOTION\n"), 7);
  EXPECT_ERROR(no_keyword, "bad.bvh:16: ", "missing MOTION");
}

TEST(BvhErrors, TruncatedFileIsReported) {
  // Fewer frame lines than announced.
  EXPECT_ERROR(SmallFile("1 2 3 4\n", "2"), "bad.bvh:20: ", "truncated file");
  // Cut inside the hierarchy.
  const std::string full = SmallFile();
  EXPECT_ERROR(full.substr(0, full.find("    End Site")),
               "bad.bvh:10: ", "end of file inside joint 'Knee'");
  // Cut inside an OFFSET, inside CHANNELS, after Frames:.
  EXPECT_ERROR(full.substr(0, full.find(" -1 0\n")), "bad.bvh:8: ", "truncated file");
  EXPECT_ERROR(full.substr(0, full.find(" Zrotation")), "bad.bvh:5: ", "truncated file");
  EXPECT_ERROR(full.substr(0, full.find("Frame Time")), "bad.bvh:18: ", "truncated file");
  EXPECT_ERROR(std::string(""), "bad.bvh:1: ", "empty file");
}

TEST(BvhErrors, FrameCountMismatchIsReported) {
  EXPECT_ERROR(SmallFile("1 2 3 4\n5 6 7 8\n9 9 9 9\n"),
               "bad.bvh:21: ", "more frames than 'Frames: 2'");
  EXPECT_ERROR(SmallFile("1 2 3 4\n", "-1"), "bad.bvh:17: ", "not a non-negative integer");
  EXPECT_ERROR(SmallFile("1 2 3 4\n", "many"), "bad.bvh:17: ", "not a non-negative integer");
}

TEST(BvhErrors, UnknownKeywordAndBadChannelAreReported) {
  std::string text = SmallFile();
  text.replace(text.find("  JOINT Knee"), 12, "  JIONT Knee");
  EXPECT_ERROR(text, "bad.bvh:6: ", "unknown keyword 'JIONT'");
  text = SmallFile();
  text.replace(text.find("Xrotation"), 9, "Wrotation");
  EXPECT_ERROR(text, "bad.bvh:9: ", "unknown channel 'Wrotation'");
  text = SmallFile();
  text.replace(text.find("CHANNELS 1 Xrotation"), 20, "CHANNELS 7 Xrotation");
  EXPECT_ERROR(text, "bad.bvh:9: ", "too large");
  text = SmallFile();
  text.replace(text.find("Yposition"), 9, "Xposition");
  EXPECT_ERROR(text, "bad.bvh:5: ", "duplicate channel 'Xposition'");
  text = SmallFile();
  text.replace(text.find("JOINT Knee"), 10, "JOINT Hips");
  EXPECT_ERROR(text, "bad.bvh:6: ", "duplicate joint name 'Hips'");
  EXPECT_ERROR("HIERARCHY\n}\n", "bad.bvh:2: ", "unmatched '}'");
  EXPECT_ERROR("BVH\n", "bad.bvh:1: ", "expected HIERARCHY");
  text = SmallFile();
  text.replace(text.find("    OFFSET 0 -1 0"), 17, "");
  EXPECT_ERROR(text, "bad.bvh:10: ", "End Site before OFFSET");  // joint without OFFSET
  text = SmallFile();
  text.replace(text.find("      OFFSET 0 -1 0"), 19, "");
  EXPECT_ERROR(text, "bad.bvh:13: ", "End Site of joint 'Knee' has no OFFSET");
  text = SmallFile();
  text.replace(text.find("Frame Time: 0.033333"), 20, "Frame Time: 0");
  EXPECT_ERROR(text, "bad.bvh:18: ", "must be > 0");
}

TEST(BvhErrors, TooDeepHierarchyIsRejectedNotRecursed) {
  std::string text = "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\n";
  for (int i = 0; i < 5000; ++i) text += "JOINT j" + std::to_string(i) + "\n{\nOFFSET 0 0 0\n";
  EXPECT_ERROR(text, "bad.bvh:", "nested deeper than 1000");
  const std::string e = ErrorOf(text);
  EXPECT_EQ(e.rfind("bad.bvh:" + std::to_string(5 + 999 * 3) + ":", 0), 0u) << e;
  // A smaller configured limit.
  const std::string e2 = ErrorOf(SmallFile(), BvhReadOptions{1.0, 1});
  EXPECT_NE(e2.find("bad.bvh:6: hierarchy nested deeper than 1"), std::string::npos) << e2;
}

TEST(BvhErrors, BadOptionsAreErrorsNotThrows) {
  EXPECT_NE(ErrorOf(SmallFile(), BvhReadOptions{0.0}).find("length_scale"), std::string::npos);
  EXPECT_NE(ErrorOf(SmallFile(), BvhReadOptions{std::nan("")}).find("length_scale"),
            std::string::npos);
  const auto missing = ReadBvhFile("/nonexistent/dir/file.bvh");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().find("/nonexistent/dir/file.bvh: cannot open"), std::string::npos);
}

TEST(BvhErrors, GarbageNeverCrashes) {
  // Every prefix of a valid file, and byte flips, either parse or return an error.
  const std::string full = SmallFile();
  for (size_t n = 0; n <= full.size(); ++n) {
    const auto r = ReadBvhString(full.substr(0, n), "prefix.bvh");
    if (!r.ok()) {
      EXPECT_EQ(r.error().rfind("prefix.bvh:", 0), 0u) << r.error();
    }
  }
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 2000; ++trial) {
    std::string t = full;
    for (int k = 0; k < 3; ++k) t[rng() % t.size()] = static_cast<char>(rng() % 256);
    const auto r = ReadBvhString(t, "flip.bvh");
    if (r.ok()) {
      // Whatever parses must also be writable and convertible.
      EXPECT_NO_THROW(WriteBvhString(*r));
    }
  }
}

TEST(BvhWriter, RejectsInconsistentClips) {
  const auto clip_or = ReadBvhString(SmallFile(), "ok.bvh");
  ASSERT_TRUE(clip_or.ok());
  Motion bad = *clip_or;
  bad.values.resize(2, 3);
  bad.values.setZero();
  EXPECT_THROW(WriteBvhString(bad), std::invalid_argument);
  bad = *clip_or;
  bad.values(0, 0) = std::nan("");
  EXPECT_THROW(WriteBvhString(bad), std::invalid_argument);
  bad = *clip_or;
  bad.joints[1].parent = 1;
  EXPECT_THROW(WriteBvhString(bad), std::invalid_argument);
  bad = *clip_or;
  bad.joints[1].name = "has\nnewline";
  EXPECT_THROW(WriteBvhString(bad), std::invalid_argument);
  bad = *clip_or;
  bad.joints[1].first_channel = 0;
  EXPECT_THROW(WriteBvhString(bad), std::invalid_argument);
  bad = *clip_or;
  bad.length_scale = 0;
  EXPECT_THROW(WriteBvhString(bad), std::invalid_argument);
  EXPECT_THROW(WriteBvhString(*clip_or, BvhWriteOptions{0}), std::invalid_argument);
  FigureSkeletonOptions clash;
  clash.world_link = "Hips";
  EXPECT_THROW(MakeFigureSkeleton(*clip_or, clash), std::invalid_argument);
  const auto unwritable = WriteBvhFile(*clip_or, "/nonexistent/dir/out.bvh");
  ASSERT_FALSE(unwritable.ok());
  EXPECT_NE(unwritable.error().find("/nonexistent/dir/out.bvh"), std::string::npos);
}

}  // namespace
}  // namespace ikopt
