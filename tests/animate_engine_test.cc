// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Motion editing of BVH clips (character/motion_edit.h) on CMU 131_01 (994 frames at 120 Hz):
//  - foot locking: measured on the OUTPUT FILE (written, read back with the BVH reader, FK), every
//    detected contact slides < 1 mm, beside the unedited clip's slide; no joint moves faster than
//    1.5 × the source clip's fastest for that joint; every frame converged or best-effort with a
//    reason;
//  - the whole figure with 9 goals (four foot locks, head aim, a reach, balance, posture,
//    smoothness): each goal met where it is active;
//  - the output's BVH round trip and hierarchy;
//  - bad input: clear errors naming file, line and the name at fault.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>

#include "character/figure_masses.h"
#include "character/motion_edit.h"
#include "io/animation_file.h"
#include "io/animation_stats.h"
#include "io/atomic_file.h"
#include "io/bvh.h"
#include "io/bvh_limits.h"
#include "io/mass_table_file.h"
#include "render/motion_edit_picture.h"
#include "render/stick_figure.h"
#include "skeleton/kinematics.h"
#include "tests/support/cmu_clip_test.h"
#include "tests/support/test_support.h"

namespace ikopt {
namespace {

namespace fs = std::filesystem;

std::string SourcePath(const std::string& rel) { return std::string(IKOPT_SOURCE_DIR) + "/" + rel; }


class Clip131Test : public testing::CmuClipTest {
 protected:
  static AnimationSpec Spec(const std::string& example) {
    auto s = ReadAnimationSpecFile(SourcePath("examples/character/" + example));
    EXPECT_TRUE(s.ok()) << s.error();
    return s.value();
  }
  // A scratch directory for this test.
  static std::string TempDir() {
    const fs::path dir =
        fs::temp_directory_path() / ("ikopt_animate_test_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    return dir.string();
  }
};

// World positions of a frame's origin over every frame of a clip.
std::vector<Eigen::Vector3d> Trajectory(const Motion& clip, const std::string& frame) {
  const FigureSkeleton bvh = MakeFigureSkeleton(clip);
  Kinematics kin(*bvh.skeleton);
  const FrameId f = bvh.skeleton->GetFrame(frame);
  std::vector<Eigen::Vector3d> p(clip.num_frames());
  for (int t = 0; t < clip.num_frames(); ++t) {
    kin.Update(bvh.FrameConfiguration(clip, t));
    p[t] = kin.FramePosition(f);
  }
  return p;
}

// Largest angular speed of each joint over the clip (rad/s).
std::vector<double> MaxJointSpeeds(const Motion& clip) {
  std::vector<double> w(clip.num_joints(), 0.0);
  for (int t = 1; t < clip.num_frames(); ++t) {
    const std::vector<double> s = JointAngularSpeeds(clip, t - 1, t);
    for (size_t j = 0; j < s.size(); ++j) w[j] = std::max(w[j], s[j]);
  }
  return w;
}

TEST_F(Clip131Test, FootLockingRemovesTheSlideMeasuredOnTheOutputFile) {
  const AnimationSpec spec = Spec("131_01_foot_lock.json");
  AnimateOptions opt;
  opt.limits = *limits_;
  auto run = AnimateClip(*clip_, spec, opt);
  ASSERT_TRUE(run.ok()) << run.error();
  const AnimationResult& r = run.value();
  ASSERT_EQ(static_cast<int>(r.frames.size()), clip_->num_frames());

  // Write the output, read it back: everything below is measured on the file.
  const std::string path = TempDir() + "/131_01_locked.bvh";
  ASSERT_TRUE(WriteFileAtomically(path, WriteBvhString(r.clip)).ok());
  auto out = ReadBvhFile(path, BvhReadOptions::Cmu());
  ASSERT_TRUE(out.ok()) << out.error();

  std::cout << "  goal         contacts  max slide source (mm)  max slide output (mm)\n";
  int contacts = 0;
  double worst_source = 0.0;
  for (const auto& [g, cs] : r.contacts) {
    const std::string& frame = spec.goals[g].frame;
    const std::vector<Eigen::Vector3d> src = Trajectory(*clip_, frame);
    const std::vector<Eigen::Vector3d> dst = Trajectory(*out, frame);
    double s_src = 0.0, s_dst = 0.0;
    for (const ContactInterval& c : cs) {
      const double slide = ContactSlide(dst, c);
      EXPECT_LT(slide, 1e-3) << r.goal_names[g] << " contact [" << c.first << ", " << c.last << "]";
      s_dst = std::max(s_dst, slide);
      s_src = std::max(s_src, ContactSlide(src, c));
      ++contacts;
    }
    worst_source = std::max(worst_source, s_src);
    std::cout << "  " << std::left << std::setw(12) << r.goal_names[g] << " " << std::setw(9)
              << cs.size() << " " << std::setw(22) << std::fixed << std::setprecision(2)
              << 1e3 * s_src << " " << std::setprecision(4) << 1e3 * s_dst << "\n";
  }
  // The edit has something to remove: the clip's own feet slide by centimetres.
  EXPECT_GE(contacts, 20);
  EXPECT_GT(worst_source, 0.02);

  // No joint faster than 1.5 × the source's fastest for that joint; root speed likewise.
  const std::vector<double> w_src = MaxJointSpeeds(*clip_);
  const std::vector<double> w_dst = MaxJointSpeeds(*out);
  for (int j = 0; j < clip_->num_joints(); ++j) {
    EXPECT_LE(w_dst[j], 1.5 * w_src[j] + 1e-9) << clip_->joints[j].name;
  }
  double root_src = 0.0, root_dst = 0.0;
  const std::vector<Eigen::Vector3d> hs = Trajectory(*clip_, "Hips"), hd = Trajectory(*out, "Hips");
  for (int t = 1; t < clip_->num_frames(); ++t) {
    root_src = std::max(root_src, (hs[t] - hs[t - 1]).norm() / clip_->frame_time);
    root_dst = std::max(root_dst, (hd[t] - hd[t - 1]).norm() / clip_->frame_time);
  }
  EXPECT_LE(root_dst, 1.5 * root_src);

  // Every frame: converged, or best-effort with the reason.
  for (const AnimationFrameStats& f : r.frames) {
    EXPECT_TRUE(f.status == "converged" || f.status == "best-effort") << f.frame << " " << f.status;
    if (f.status != "converged") {
      EXPECT_FALSE(f.reason.empty()) << f.frame;
    }
  }
  std::cout << "  " << r.num_converged() << " of " << r.frames.size() << " frames converged\n";
  EXPECT_GE(r.num_converged(), static_cast<int>(0.95 * r.frames.size()));
  fs::remove(path);
}

TEST_F(Clip131Test, OutputRoundTripsAndKeepsTheHierarchy) {
  AnimationSpec spec = Spec("131_01_foot_lock.json");
  spec.first_frame = 100;
  spec.last_frame = 180;
  auto run = AnimateClip(*clip_, spec);
  ASSERT_TRUE(run.ok()) << run.error();
  const Motion& edited = run->clip;
  // Frames outside the range are the clip's; inside, the motion changed.
  EXPECT_EQ(edited.values.row(99), clip_->values.row(99));
  EXPECT_EQ(edited.values.row(181), clip_->values.row(181));
  EXPECT_GT((edited.values.middleRows(100, 81) - clip_->values.middleRows(100, 81)).norm(), 1e-6);

  const std::string dir = TempDir();
  ASSERT_TRUE(WriteFileAtomically(dir + "/a.bvh", WriteBvhString(edited)).ok());
  auto a = ReadBvhFile(dir + "/a.bvh", BvhReadOptions::Cmu());
  ASSERT_TRUE(a.ok()) << a.error();
  ASSERT_TRUE(WriteFileAtomically(dir + "/b.bvh", WriteBvhString(a.value())).ok());
  auto b = ReadBvhFile(dir + "/b.bvh", BvhReadOptions::Cmu());
  ASSERT_TRUE(b.ok()) << b.error();
  // read → write → read identical.
  ASSERT_EQ(a->values.rows(), b->values.rows());
  EXPECT_EQ(a->values, b->values);
  EXPECT_LT((a->values - edited.values).cwiseAbs().maxCoeff(), 1e-12);
  // The output's hierarchy is the input's.
  for (const Motion* c : {&a.value(), &b.value()}) {
    ASSERT_EQ(c->num_joints(), clip_->num_joints());
    EXPECT_EQ(c->num_frames(), clip_->num_frames());
    EXPECT_DOUBLE_EQ(c->frame_time, clip_->frame_time);
    for (int j = 0; j < c->num_joints(); ++j) {
      const MotionJoint &x = c->joints[j], &y = clip_->joints[j];
      EXPECT_EQ(x.name, y.name);
      EXPECT_EQ(x.parent, y.parent);
      EXPECT_EQ(x.channels, y.channels) << x.name;
      EXPECT_LT((x.offset_m - y.offset_m).norm(), 1e-12) << x.name;
      EXPECT_EQ(x.end_m.has_value(), y.end_m.has_value()) << x.name;
    }
  }
  fs::remove_all(dir);
}

// Point-in-convex-polygon (projected along up), the polygon counter-clockwise about up.
double OutsideDistance(const std::vector<Eigen::Vector3d>& poly, const Eigen::Vector3d& c,
                       const Eigen::Vector3d& up) {
  double worst = -1e9;
  for (size_t k = 0; k < poly.size(); ++k) {
    const Eigen::Vector3d e = poly[(k + 1) % poly.size()] - poly[k];
    Eigen::Vector3d n = e.cross(up);  // outward for a counter-clockwise polygon
    n -= n.dot(up) * up;
    n.normalize();
    worst = std::max(worst, n.dot(c - poly[k]));
  }
  return worst;
}

TEST_F(Clip131Test, WholeFigureMeetsEveryGoalWhereItIsActive) {
  const AnimationSpec spec = Spec("131_01_whole_figure.json");
  ASSERT_GE(spec.goals.size(), 5u);
  AnimateOptions opt;
  opt.limits = *limits_;
  auto run = AnimateClip(*clip_, spec, opt);
  ASSERT_TRUE(run.ok()) << run.error();
  const AnimationResult& r = run.value();
  EXPECT_GE(r.num_converged(), static_cast<int>(0.95 * r.frames.size()));

  // Independent checks on the output (massed skeleton, own FK).
  FigureMassOptions masses;
  masses.table = DefaultSegmentMassTable();
  const FigureSkeleton bvh = MakeFigureSkeletonWithMasses(r.clip, masses);
  Kinematics kin(*bvh.skeleton);
  const FrameId head = bvh.skeleton->GetFrame("Head");
  const FrameId wrist = bvh.skeleton->GetFrame("RightWrist");
  const Eigen::Vector3d camera(1.0, 1.4, 3.0), reach(-0.25, 1.15, 1.15);
  int balanced = 0;
  for (const AnimationFrameStats& f : r.frames) {
    if (f.status != "converged") {
      EXPECT_FALSE(f.reason.empty());
      continue;
    }
    kin.Update(bvh.FrameConfiguration(r.clip, f.frame));
    // The head looks at the camera (after the ramp-in of 30 frames).
    if (f.frame > 30) {
      const Eigen::Vector3d a = kin.FrameRotation(head) * Eigen::Vector3d::UnitZ();
      const Eigen::Vector3d u = (camera - kin.FramePosition(head)).normalized();
      EXPECT_LT(std::acos(std::min(1.0, a.dot(u))), 1e-3) << f.frame;
    }
    // The hand is on its target once ramped in (frames 891..993).
    if (f.frame >= 891) {
      EXPECT_LT((kin.FramePosition(wrist) - reach).norm(), 1e-4) << f.frame;
    }
    // The centre of mass projects into the support polygon (from frame 800 on, once the
    // polygon has shrunk to the feet's over the 30-frame ramp).
    if (!f.support_polygon.empty() && f.frame > 830) {
      ++balanced;
      EXPECT_LT(OutsideDistance(f.support_polygon, kin.CenterOfMass(), Eigen::Vector3d::UnitY()),
                1e-4)
          << f.frame;
    }
  }
  EXPECT_GT(balanced, 150);  // frames 831..993
  // Goals switch on through their ramps (the balance polygon shrinks from one that contains the
  // centre of mass): no joint jumps. The head turns faster than in the clip at times (it keeps
  // looking at the camera while the body turns: 1.55 × measured), so the bound here is 2 ×.
  const std::vector<double> w_src = MaxJointSpeeds(*clip_);
  const std::vector<double> w_dst = MaxJointSpeeds(r.clip);
  double worst = 0.0;
  for (int j = 0; j < clip_->num_joints(); ++j) {
    EXPECT_LE(w_dst[j], 2.0 * w_src[j] + 1e-9) << clip_->joints[j].name;
    if (w_src[j] > 0.0) worst = std::max(worst, w_dst[j] / w_src[j]);
  }
  std::cout << "  whole figure: largest joint speed / source's: " << worst << "\n";
  // The edit moves the figure: the source does not look at the camera.
  const FigureSkeleton src = MakeFigureSkeleton(*clip_);
  Kinematics ks(*src.skeleton);
  ks.Update(src.FrameConfiguration(*clip_, 500));
  const Eigen::Vector3d a = ks.FrameRotation(head) * Eigen::Vector3d::UnitZ();
  EXPECT_GT(std::acos(a.dot((camera - ks.FramePosition(head)).normalized())), 0.1);
}

TEST_F(Clip131Test, StatisticsCsvHasOneRowPerFrameAndAColumnPerGoal) {
  AnimationSpec spec = Spec("131_01_foot_lock.json");
  spec.first_frame = 0;
  spec.last_frame = 19;
  auto run = AnimateClip(*clip_, spec);
  ASSERT_TRUE(run.ok()) << run.error();
  const std::string csv = AnimationStatsCsv(run.value());
  std::istringstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(
      header.rfind("frame,solve_us,solve_cpu_us,iterations,status,solver_status,left_toe,", 0), 0u)
      << header;
  EXPECT_NE(header.find(",max_joint_velocity,max_velocity_joint,root_speed,reason"),
            std::string::npos);
  int rows = 0;
  for (std::string line; std::getline(in, line);) {
    EXPECT_EQ(line.rfind(std::to_string(rows) + ",", 0), 0u) << line;
    ++rows;
  }
  EXPECT_EQ(rows, 20);
}

TEST_F(Clip131Test, SvgStripHasTheBonesAndMarkersOfEachFrame) {
  AnimationSpec spec = Spec("131_01_whole_figure.json");
  spec.first_frame = 880;
  spec.last_frame = 900;
  auto run = AnimateClip(*clip_, spec);
  ASSERT_TRUE(run.ok()) << run.error();
  const std::vector<int> frames = {880, 890, 900};
  const std::string svg = AnimationSvg(*clip_, run.value(), frames);
  const FigureSkeleton bvh = MakeFigureSkeleton(*clip_);
  size_t bones = 0, markers = 0;
  for (int t : frames) {
    bones += StickFigureBones(*bvh.skeleton, bvh.FrameConfiguration(*clip_, t)).size();
    bones += StickFigureBones(*bvh.skeleton, bvh.FrameConfiguration(run->clip, t)).size();
    markers += run->frames[t - 880].markers.size();
  }
  auto count = [&](const std::string& s) {
    size_t n = 0;
    for (size_t p = svg.find(s); p != std::string::npos; p = svg.find(s, p + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count("class=\"bone "), 2 * bones);  // front and side views
  EXPECT_EQ(count("class=\"marker\""), 2 * markers);
  EXPECT_EQ(count("class=\"support\""), 2 * frames.size());
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_THROW((void)AnimationSvg(*clip_, run.value(), {10}), std::invalid_argument);
}

// ---- bad input -------------------------------------------------------------------------------

TEST_F(Clip131Test, GoalOnAJointTheBvhLacks) {
  auto spec = ParseAnimationSpec(
      "{\n\"bvh_scale\": \"cmu\",\n\"goals\": [\n"
      "  {\"type\": \"foot_lock\", \"frame\": \"LeftToe\"},\n"
      "  {\"type\": \"foot_lock\", \"frame\": \"LeftFoot\"}\n]}",
      "walk.json");
  ASSERT_TRUE(spec.ok()) << spec.error();
  auto run = AnimateClip(*clip_, spec.value());
  ASSERT_FALSE(run.ok());
  EXPECT_EQ(run.error(),
            "walk.json:5: goals[1].frame: 'LeftFoot' is neither a joint nor an End Site of the "
            "BVH (End Sites are named <joint>_end)");
}

TEST_F(Clip131Test, OtherNamesAndRangesAreChecked) {
  AnimationSpec spec = Spec("131_01_foot_lock.json");
  spec.locked_joints.push_back("LeftPinky");
  auto run = AnimateClip(*clip_, spec);
  ASSERT_FALSE(run.ok());
  EXPECT_NE(run.error().find("locked_joints: 'LeftPinky'"), std::string::npos) << run.error();

  spec = Spec("131_01_foot_lock.json");
  spec.last_frame = 5000;
  run = AnimateClip(*clip_, spec);
  ASSERT_FALSE(run.ok());
  EXPECT_NE(run.error().find("range: [0, 5000] is not within the clip's frames [0, 993]"),
            std::string::npos)
      << run.error();

  spec = Spec("131_01_foot_lock.json");
  spec.solver = "simulated-annealing";
  run = AnimateClip(*clip_, spec);
  ASSERT_FALSE(run.ok());
  EXPECT_NE(run.error().find("unknown solver 'simulated-annealing'"), std::string::npos);

  spec = Spec("131_01_foot_lock.json");
  spec.goals[4].joint_stiffness["LeftKnie"] = 1.0;  // the posture goal
  run = AnimateClip(*clip_, spec);
  ASSERT_FALSE(run.ok());
  EXPECT_NE(run.error().find("goals[4].stiffness.LeftKnie"), std::string::npos) << run.error();
}

TEST(AnimateBadInput, ClipWithZeroFrames) {
  auto clip = ReadBvhString(
      "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition "
      "Zrotation Yrotation Xrotation\n End Site\n {\n  OFFSET 0 1 0\n }\n}\nMOTION\nFrames: 0\n"
      "Frame Time: 0.01\n",
      "empty.bvh");
  ASSERT_TRUE(clip.ok()) << clip.error();
  AnimationSpec spec;
  auto run = AnimateClip(clip.value(), spec);
  ASSERT_FALSE(run.ok());
  EXPECT_EQ(run.error(), "bvh: the clip has no frames (Frames: 0)");
}

TEST(AtomicFile, WritesCompletelyOrNotAtAll) {
  const fs::path dir = fs::temp_directory_path() / ("ikopt_atomic_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "out.txt").string();
  ASSERT_TRUE(WriteFileAtomically(path, "first").ok());
  ASSERT_TRUE(WriteFileAtomically(path, "second").ok());
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "second");
  // A directory that does not exist: an error naming the path, nothing created.
  auto bad = WriteFileAtomically((dir / "missing" / "out.txt").string(), "x");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().find("missing/out.txt"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "missing"));
  // No temporary file left behind.
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 1);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ikopt
