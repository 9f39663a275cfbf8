// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Motion retargeting (character/retarget.h, `ikopt retarget`): the CMU clip 131_01 on the
// Unitree H1 and on Atlas with the project's maps (data/retarget/), judged on the MOTION.csv
// text read back (io/retarget_motion_file.h): every frame converged or best-effort with a
// reason, joint limits exact, joint speeds within their limits, contact points still (< 1 mm
// horizontally) during each contact and never more than 1 mm below the floor; the same bytes on
// every run and from concurrent runs; bad maps and clips rejected with one line naming the file
// and the field.
#include "character/retarget.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>

#include "character/foot_contacts.h"
#include "io/bvh.h"
#include "io/retarget_map_file.h"
#include "io/retarget_motion_file.h"
#include "io/retarget_stats.h"
#include "io/urdf_loader.h"
#include "skeleton/kinematics.h"
#include "support/test_support.h"

namespace ikopt {
namespace {

constexpr const char* kClip = "bvh_cmu/131_01.bvh";
constexpr const char* kH1 = "unitree_h1/h1.urdf";
constexpr const char* kAtlas = "atlas/atlas_minimal_contact.urdf";

std::string MapPath(const std::string& name) {
  return std::string(IKOPT_SOURCE_DIR) + "/data/retarget/" + name;
}

struct Case {
  Motion clip;
  std::shared_ptr<const Skeleton> robot;
  RetargetMap map;
  std::string robot_path;
};

Case Load(const char* model, const std::string& map_file) {
  Case c;
  Expected<RetargetMap> m = ReadRetargetMapFile(MapPath(map_file));
  EXPECT_TRUE(m.ok()) << m.error();
  c.map = m.value();
  BvhReadOptions read;
  read.length_scale = c.map.bvh_scale;
  Expected<Motion> clip = ReadBvhFile(testing::ModelPath(kClip), read);
  EXPECT_TRUE(clip.ok()) << clip.error();
  c.clip = clip.value();
  UrdfOptions uo;
  uo.floating_base = true;
  c.robot_path = testing::ModelPath(model);
  Expected<Skeleton> sk = LoadUrdfFile(c.robot_path, uo);
  EXPECT_TRUE(sk.ok()) << sk.error();
  c.robot = std::make_shared<const Skeleton>(sk.value());
  return c;
}

// The checks of issue #15 on the written CSV, read back.
void CheckMotion(const Case& c, const RetargetResult& r) {
  const Skeleton& sk = *c.robot;
  // Status of every frame.
  for (const RetargetFrameStats& f : r.frames) {
    ASSERT_TRUE(f.status == "converged" || (f.status == "best-effort" && !f.reason.empty()))
        << "frame " << f.frame << ": " << f.status << " " << f.reason;
  }
  Expected<RobotMotion> m = ParseRobotMotionCsv(RobotMotionCsv(r), "motion.csv");
  ASSERT_TRUE(m.ok()) << m.error();
  ASSERT_EQ(m->num_frames(), c.clip.num_frames());
  const double dt = c.clip.frame_time;
  double worst_speed = 0.0;
  for (size_t j = 0; j < m->dof_names.size(); ++j) {
    const int d = sk.GetDof(m->dof_names[j]);
    const double lo = sk.lower_limits()[d], hi = sk.upper_limits()[d], v = sk.speed_limits()[d];
    for (int t = 0; t < m->num_frames(); ++t) {
      const double q = m->joints(t, static_cast<int>(j));
      ASSERT_GE(q, lo) << m->dof_names[j] << " frame " << t;
      ASSERT_LE(q, hi) << m->dof_names[j] << " frame " << t;
      if (t > 0 && std::isfinite(v)) {
        const double ratio = std::abs(q - m->joints(t - 1, static_cast<int>(j))) / (v * dt);
        worst_speed = std::max(worst_speed, ratio);
        ASSERT_LE(ratio, 1.0 + 1e-9) << m->dof_names[j] << " frame " << t;
      }
    }
  }
  EXPECT_GT(worst_speed, 0.1);  // the limits are exercised, not vacuous
  // Contact points: FK of the read-back poses.
  Kinematics kin(sk);
  int contacts = 0;
  for (size_t i = 0; i < c.map.links.size(); ++i) {
    const RetargetLink& l = c.map.links[i];
    if (!l.contact) continue;
    const FrameId f = sk.GetFrame(l.robot);
    std::vector<Eigen::Vector3d> p(m->num_frames());
    for (int t = 0; t < m->num_frames(); ++t) {
      kin.Update(m->Configuration(sk, t));
      p[t] = kin.PointPosition(f, l.point);
      ASSERT_GE(p[t].z(), -1e-3) << l.robot << " frame " << t;
      for (const Eigen::Vector3d& fp : l.floor_points) {
        ASSERT_GE(kin.PointPosition(f, fp).z(), -1e-3) << l.robot << " floor point, frame " << t;
      }
    }
    ASSERT_FALSE(r.contacts[i].empty()) << l.robot;
    for (const ContactInterval& ci : r.contacts[i]) {
      ++contacts;
      for (int t = ci.first; t <= ci.last; ++t) {
        const Eigen::Vector3d d = p[t] - p[ci.first];
        ASSERT_LT(std::hypot(d.x(), d.y()), 1e-3)
            << l.robot << " contact " << ci.first << "-" << ci.last << " frame " << t;
      }
      // Settled onto the floor after touchdown.
      const int settled = ci.first + c.map.touchdown_frames;
      if (settled <= ci.last) {
        EXPECT_LT(std::abs(p[settled].z()), 1e-3) << l.robot;
      }
    }
  }
  EXPECT_GE(contacts, 4);
}

class RetargetTest : public ::testing::Test {
 protected:
  void SetUp() override { IKOPT_SKIP_WITHOUT_MODELS(kClip, kH1, kAtlas); }
};

TEST_F(RetargetTest, H1FollowsTheWholeClip) {
  const Case c = Load(kH1, "h1_cmu.json");
  Expected<RetargetResult> r = RetargetClip(c.clip, c.robot, c.robot_path, c.map);
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_EQ(r->frames.size(), 994u);
  EXPECT_NEAR(r->scale, 1.2, 0.1);  // robot leg / clip leg
  CheckMotion(c, r.value());
  // Tracking is real: the pelvis follows the clip's hips (which travel metres) within 10 cm on
  // average (the robot's proportions are not the actor's).
  double pelvis = 0.0;
  for (const RetargetFrameStats& f : r->frames) pelvis += f.position_error[0];
  EXPECT_LT(pelvis / r->frames.size(), 0.1);
  double travel = 0.0;  // the robot's root: path length over the floor
  for (size_t t = 1; t < r->q.size(); ++t) travel += (r->q[t] - r->q[t - 1]).head<2>().norm();
  EXPECT_GT(travel, 1.0);
}

TEST_F(RetargetTest, AtlasFollowsTheWholeClip) {
  const Case c = Load(kAtlas, "atlas_cmu.json");
  Expected<RetargetResult> r = RetargetClip(c.clip, c.robot, c.robot_path, c.map);
  ASSERT_TRUE(r.ok()) << r.error();
  CheckMotion(c, r.value());
}

TEST_F(RetargetTest, SameBytesEveryRunAndFromConcurrentRuns) {
  const Case c = Load(kH1, "h1_cmu.json");
  RetargetOptions o;
  o.first_frame = 30;
  o.last_frame = 180;
  auto run = [&] {
    Expected<RetargetResult> r = RetargetClip(c.clip, c.robot, c.robot_path, c.map, o);
    return r.ok() ? RobotMotionCsv(r.value()) : r.error();
  };
  const std::string a = run(), b = run();
  EXPECT_EQ(a, b);
  std::string t1, t2;
  std::thread x([&] { t1 = run(); }), y([&] { t2 = run(); });
  x.join();
  y.join();
  EXPECT_EQ(a, t1);
  EXPECT_EQ(a, t2);
  // The header names every joint column once; the first row is frame 30.
  EXPECT_EQ(a.rfind("frame,time,root_x,root_y,root_z,root_qx,root_qy,root_qz,root_qw,", 0), 0u);
  EXPECT_NE(a.find("\n30,0.2499"), std::string::npos);  // frame 30 at 1/120 s
}

TEST_F(RetargetTest, StatsHaveOneRowPerFrame) {
  const Case c = Load(kH1, "h1_cmu.json");
  RetargetOptions o;
  o.first_frame = 0;
  o.last_frame = 59;
  Expected<RetargetResult> r = RetargetClip(c.clip, c.robot, c.robot_path, c.map, o);
  ASSERT_TRUE(r.ok()) << r.error();
  const std::string s = RetargetStatsCsv(r.value());
  EXPECT_EQ(std::count(s.begin(), s.end(), '\n'), 61);
  EXPECT_NE(s.find("left_ankle_link<-LeftAnkle:contact_slide"), std::string::npos);
}

// Bad input: one line naming the map file, its line and the field.
std::string Error(const Case& c, const std::string& map_text, const Motion* clip = nullptr) {
  Expected<RetargetMap> m = ParseRetargetMap(map_text, "bad.json");
  if (!m.ok()) return m.error();
  Expected<RetargetResult> r = RetargetClip(clip ? *clip : c.clip, c.robot, "h1.urdf", m.value());
  return r.ok() ? "" : r.error();
}

const char* kMapHead = "{\"bvh_scale\": \"cmu\", \"robot_root\": \"pelvis\",\n";

TEST_F(RetargetTest, BadMapsNameTheFileAndField) {
  const Case c = Load(kH1, "h1_cmu.json");
  const std::string links =
      "\"links\": [{\"robot\": \"pelvis\", \"bvh\": \"Hips\"},\n"
      "  {\"robot\": \"left_ankle_link\", \"bvh\": \"LeftAnkle\", \"contact\": true}]}";
  EXPECT_EQ(Error(c, std::string(kMapHead) + links), "");
  EXPECT_EQ(
      Error(c, std::string(kMapHead) + "\"links\": [{\"robot\": \"pelvis\", \"bvh\": \"Hips\"},\n"
                                       "  {\"robot\": \"left_foot\", \"bvh\": \"LeftAnkle\"}]}"),
      "bad.json:3: links[1].robot: 'left_foot' is not a link of h1.urdf");
  EXPECT_EQ(Error(c, std::string(kMapHead) +
                         "\"links\": [{\"robot\": \"pelvis\", \"bvh\": \"Pelvis\"}]}"),
            "bad.json:2: links[0].bvh: 'Pelvis' is neither a joint nor an End Site of the BVH "
            "(End Sites are named <joint>_end)");
  EXPECT_EQ(Error(c, "{\"robot_root\": \"base_link\",\n" + links),
            "bad.json:1: robot_root: 'base_link' is not a link of h1.urdf");
  EXPECT_EQ(Error(c, "{\"robot_root\": \"torso_link\",\n" + links),
            "bad.json:1: robot_root: 'torso_link' is not the root link of h1.urdf (the floating "
            "base must carry it)");
  EXPECT_EQ(
      Error(c, std::string(kMapHead) + "\"rest_pose\": {\n \"left_knee_joint\": 3},\n" + links),
      "bad.json:3: rest_pose.left_knee_joint: 3 is outside the joint's limits [-0.26, "
      "2.05]");
  EXPECT_EQ(Error(c, std::string(kMapHead) + "\"rest_pose\": {\"knee\": 0},\n" + links),
            "bad.json:2: rest_pose.knee: 'knee' is not a joint of h1.urdf");
  EXPECT_EQ(Error(c, std::string(kMapHead) + "\"colour\": 1,\n" + links)
                .rfind("bad.json:2: colour: unknown key", 0),
            0u);
  EXPECT_EQ(Error(c, std::string(kMapHead) + "\"scale\": -2,\n" + links),
            "bad.json:2: scale: must be > 0, got -2");
  EXPECT_EQ(
      Error(c, std::string(kMapHead) + "\"links\": [{\"robot\": \"pelvis\", \"bvh\": \"Hips\"}]}"),
      "bad.json: scale: \"auto\" needs at least one contact link (or give a number)");
}

TEST_F(RetargetTest, AClipFiftyMetresTallIsRefused) {
  const Case c = Load(kH1, "h1_cmu.json");
  // 131_01 read at 2.06 m per BVH unit instead of 0.0564: a figure about 50 m tall.
  BvhReadOptions read;
  read.length_scale = 2.06;
  Expected<Motion> giant = ReadBvhFile(testing::ModelPath(kClip), read);
  ASSERT_TRUE(giant.ok());
  const std::string e =
      Error(c,
            "{\"bvh_scale\": 2.06, \"robot_root\": \"pelvis\", \"links\": [{\"robot\": "
            "\"pelvis\", \"bvh\": \"Hips\"}, {\"robot\": \"left_ankle_link\", \"bvh\": "
            "\"LeftAnkle\", \"contact\": true}]}",
            &giant.value());
  EXPECT_EQ(e.rfind("bad.json: bvh_scale: at 2.06 m per BVH unit the clip's figure is ", 0), 0u)
      << e;
  EXPECT_NE(e.find(" m tall in its rest pose (a humanoid is 0.2-4 m): set bvh_scale"),
            std::string::npos)
      << e;
}

TEST(RetargetMotionFile, BadCsvIsRefusedWithItsLine) {
  EXPECT_EQ(ParseRobotMotionCsv("frame,time\n", "m.csv").error(),
            "m.csv:1: header: expected frame,time,root_x,root_y,root_z,root_qx,root_qy,root_qz,"
            "root_qw,<joints>");
  const std::string head = "frame,time,root_x,root_y,root_z,root_qx,root_qy,root_qz,root_qw,j\n";
  EXPECT_TRUE(ParseRobotMotionCsv(head + "0,0,0,0,1,0,0,0,1,0.5\n", "m.csv").ok());
  EXPECT_EQ(ParseRobotMotionCsv(head + "0,0,0,0,1,0,0,0,1\n", "m.csv").error(),
            "m.csv:2: expected 10 fields, got 9");
  EXPECT_EQ(ParseRobotMotionCsv(head + "0,0,0,0,1,0,0,0,1,nan\n", "m.csv").error(),
            "m.csv:2: j: not a finite number: 'nan'");
  EXPECT_EQ(ParseRobotMotionCsv(head + "0,0,0,0,1,0,0,0,2,0\n", "m.csv").error(),
            "m.csv:2: root_q: not a unit quaternion");
}

TEST(SkeletonSpeedLimits, ComeFromTheUrdf) {
  const std::string urdf =
      "<robot name='r'><link name='a'/><link name='b'/><link name='c'/>"
      "<joint name='j1' type='revolute'><parent link='a'/><child link='b'/>"
      "<limit lower='-1' upper='1' velocity='2.5' effort='1'/></joint>"
      "<joint name='j2' type='revolute'><parent link='b'/><child link='c'/>"
      "<limit lower='-1' upper='1' velocity='0' effort='1'/></joint></robot>";
  Expected<Skeleton> sk = LoadUrdfString(urdf, "r.urdf");
  ASSERT_TRUE(sk.ok()) << sk.error();
  EXPECT_EQ(sk->speed_limits()[sk->GetDof("j1")], 2.5);
  EXPECT_TRUE(std::isinf(sk->speed_limits()[sk->GetDof("j2")]));  // 0: none
  std::string bad = urdf;
  bad.replace(bad.find("velocity='2.5'"), 14, "velocity='-1'");
  EXPECT_EQ(LoadUrdfString(bad, "r.urdf").error(),
            "r.urdf: joint 'j1': <limit velocity> must be >= 0");
}

}  // namespace
}  // namespace ikopt
