// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Animate goal files (io/animation_file.h): the shipped examples parse; every mistake is an
// error naming the file, the line and the JSON path.
#include <gtest/gtest.h>

#include "io/animation_file.h"
#include "io/bvh.h"
#include "tests/support/test_support.h"

namespace ikopt {
namespace {

std::string Example(const std::string& name) {
  return std::string(IKOPT_SOURCE_DIR) + "/examples/character/" + name;
}

std::string ErrorOf(const std::string& text) {
  auto r = ParseAnimationSpec(text, "walk.json");
  return r.ok() ? std::string() : r.error();
}

TEST(AnimateFile, ShippedExamplesParse) {
  for (const char* name : {"131_01_foot_lock.json", "131_01_whole_figure.json"}) {
    auto spec = ReadAnimationSpecFile(Example(name));
    ASSERT_TRUE(spec.ok()) << spec.error();
    EXPECT_NEAR(spec->bvh_scale, kCmuLengthScale, 1e-15) << name;
    EXPECT_FALSE(spec->goals.empty()) << name;
  }
}

TEST(AnimateFile, EveryKeyIsRead) {
  const std::string text = R"({
    "bvh_scale": 0.01, "up": [0, 0, 2], "range": [5, null],
    "contacts": {"height_on": 0.02, "height_off": 0.04, "speed_on": 0.2, "speed_off": 0.4,
                 "min_frames": 3, "max_gap_frames": 1, "ground": 0.1},
    "locked_joints": ["LThumb"], "lock_static_channels": false, "body_mass_kg": 60,
    "solver": {"name": "lm", "max_iterations": 7, "step_tolerance": 1e-6,
               "position_tolerance": 2e-4, "rotation_tolerance": 3e-3},
    "goals": [
      {"type": "foot_lock", "name": "lt", "frame": "LeftToe", "point": [0, 0, 0.01], "weight": 2,
       "release_frames": 4, "track": false, "track_weight": 0.5, "contacts": {"speed_on": 0.1}},
      {"type": "position", "frame": "RightWrist", "offset": [0, 0.1, 0], "frames": [10, 20],
       "ramp_frames": 3, "position_tolerance": 0.01},
      {"type": "aim", "frame": "Head", "axis": [0, 0, 1], "target": [1, 2, 3]},
      {"type": "direction", "frame": "lhand", "axis": [0, 1, 0], "direction": [0, 0, 1]},
      {"type": "balance", "feet": [{"frames": ["LeftAnkle", "LeftToe_end"], "half_width": 0.04}]},
      {"type": "posture", "weight": 0.1, "stiffness": 2, "joints": {"Hips": 0}},
      {"type": "smoothness", "reference": "previous"}
    ]})";
  auto r = ParseAnimationSpec(text, "all.json");
  ASSERT_TRUE(r.ok()) << r.error();
  const AnimationSpec& s = *r;
  EXPECT_EQ(s.bvh_scale, 0.01);
  EXPECT_TRUE(s.up.isApprox(Eigen::Vector3d::UnitZ()));
  EXPECT_EQ(*s.first_frame, 5);
  EXPECT_FALSE(s.last_frame.has_value());
  EXPECT_EQ(s.contacts.min_frames, 3);
  EXPECT_EQ(*s.contacts.ground, 0.1);
  EXPECT_TRUE(s.contacts.up.isApprox(Eigen::Vector3d::UnitZ()));
  EXPECT_EQ(s.locked_joints, std::vector<std::string>{"LThumb"});
  EXPECT_FALSE(s.lock_static_channels);
  EXPECT_EQ(s.body_mass_kg, 60);
  EXPECT_EQ(s.solver, "lm");
  EXPECT_EQ(s.solver_options.max_iterations, 7);
  EXPECT_EQ(s.position_tolerance, 2e-4);
  ASSERT_EQ(s.goals.size(), 7u);
  const AnimationGoal& lock = s.goals[0];
  EXPECT_EQ(lock.kind, AnimationGoal::Kind::kFootLock);
  EXPECT_EQ(lock.name, "lt");
  EXPECT_EQ(lock.weight, 2);
  EXPECT_FALSE(lock.track);
  EXPECT_EQ(lock.track_weight, 0.5);
  ASSERT_TRUE(lock.contacts.has_value());
  EXPECT_EQ(lock.contacts->speed_on, 0.1);
  EXPECT_EQ(lock.contacts->min_frames, 3);  // inherited from the file's contacts
  EXPECT_EQ(lock.where, "all.json:9: goals[0]");
  EXPECT_TRUE(s.goals[1].offset.has_value());
  EXPECT_EQ(s.goals[1].first_frame, 10);
  EXPECT_EQ(s.goals[1].last_frame, 20);
  EXPECT_EQ(s.goals[1].ramp_frames, 3);
  EXPECT_EQ(s.goals[1].position_tolerance, 0.01);
  EXPECT_EQ(s.goals[4].feet[0].frames.size(), 2u);
  EXPECT_EQ(s.goals[4].feet[0].half_width, 0.04);
  EXPECT_EQ(s.goals[5].joint_stiffness.at("Hips"), 0.0);
  EXPECT_TRUE(s.goals[6].smooth_previous_only);
}

TEST(AnimateFile, ErrorsNameFileLineAndPath) {
  EXPECT_EQ(ErrorOf("{\n\"goals\": [\n {\"type\": \"aim\", \"frame\": \"Head\", \"axis\": [0, 1],\n"
                    "  \"target\": [0, 1, 2]}]}"),
            "walk.json:3: goals[0].axis: expected 3 numbers");
  EXPECT_EQ(
      ErrorOf("{\"goals\": [],\n \"weigth\": 1}").rfind("walk.json:2: weigth: unknown key", 0), 0u);
  EXPECT_EQ(ErrorOf("{\"goals\": [{\"type\": \"teleport\"}]}")
                .find("goals[0].type: unknown goal type 'teleport'"),
            std::string("walk.json:1: ").size());
  EXPECT_NE(ErrorOf("{\"goals\": [{\"type\": \"position\", \"frame\": \"a\", \"target\": [0,0,0], "
                    "\"offset\": [0,0,0]}]}")
                .find("exactly one of \"target\" and \"offset\""),
            std::string::npos);
  EXPECT_EQ(ErrorOf("{\"goals\": [{\"type\": \"foot_lock\"}]}"),
            "walk.json:1: goals[0].frame: missing");
  EXPECT_NE(ErrorOf("{\"goals\": [{\"type\": \"foot_lock\", \"frame\": \"a\", \"weight\": -1}]}")
                .find("goals[0].weight: must be >= 0"),
            std::string::npos);
  EXPECT_NE(ErrorOf("{\"contacts\": {\"height_on\": 0.1, \"height_off\": 0.05}, \"goals\": []}")
                .find("contacts.height_off: must be finite and >= height_on"),
            std::string::npos);
  EXPECT_NE(ErrorOf("{\"bvh_scale\": \"inch\", \"goals\": []}").find("bvh_scale"),
            std::string::npos);
  EXPECT_NE(ErrorOf("{\"range\": [9, 3], \"goals\": []}").find("range: first > last"),
            std::string::npos);
  EXPECT_NE(ErrorOf("{\"goals\": [{\"type\": \"smoothness\", \"reference\": \"next\"}]}")
                .find("goals[0].reference"),
            std::string::npos);
  EXPECT_EQ(ErrorOf("{}"), "walk.json:1: goals: missing");
  EXPECT_EQ(ErrorOf("{\n\"goals\": [\n").rfind("walk.json:3: invalid JSON at column 1: ", 0), 0u);
  auto missing = ReadAnimationSpecFile("/nonexistent.json");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error(), "/nonexistent.json: cannot open file");
}

}  // namespace
}  // namespace ikopt
