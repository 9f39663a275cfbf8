// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// The animate "collision" goal (character/motion_edit.h over character/bone_capsules.h) on CMU
// 131_01, frames 840–960 (the figure stands): a position goal pulls the right hand (RFingers)
// to where the chest joint is, into the torso, with the four foot locks of
// 131_01_foot_lock.json. A second position goal (weight 100) keeps the chest joint on the
// clip's trajectory, so the torso does not walk away from the target (a world point).
//  - without the collision goal the hand reaches it: a hand capsule penetrates a torso capsule;
//  - with it (margin m) every pair the goal checks is ≥ m − tolerance in every edited frame
//    (measured on the output clip by the capsule distances), the hand ends up pressed against
//    the torso (within a centimetre of the margin), and the feet stay locked as before (< 1 mm
//    slide per contact, measured on the output by forward kinematics);
//  - bad collision goals are one-line errors naming the file and the field.
#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <sstream>

#include "character/bone_capsules.h"
#include "character/figure.h"
#include "character/motion_edit.h"
#include "collision/link_distance.h"
#include "io/animation_file.h"
#include "io/bvh.h"
#include "io/bvh_limits.h"
#include "skeleton/kinematics.h"
#include "tests/support/cmu_clip_test.h"
#include "tests/support/test_support.h"

namespace ikopt {
namespace {

constexpr int kFirst = 840, kLast = 960, kReachFrom = 850;
constexpr double kMargin = 0.02;

class AnimateCollisionTest : public testing::CmuClipTest {
 protected:
  // The goal file: foot locks, the reach into the chest, optionally the collision goal.
  // reach = false switches the reach and the chest goal off (weight 0): foot locking only.
  static std::string GoalText(const std::string& collision, bool reach = true) {
    const FigureSkeleton fig = MakeFigureSkeleton(*clip_);
    Kinematics kin(*fig.skeleton);
    kin.Update(fig.FrameConfiguration(*clip_, kReachFrom));
    const Eigen::Vector3d chest = kin.FramePosition(*fig.skeleton->FindFrame("Chest"));
    std::ostringstream s;
    s.precision(17);
    s << R"({"bvh_scale": "cmu", "range": [)" << kFirst << ", " << kLast << R"(],
  "contacts": {"height_on": 0.08, "height_off": 0.10, "speed_on": 0.25, "speed_off": 0.5,
               "min_frames": 6, "max_gap_frames": 2},
  "locked_joints": ["LThumb", "RThumb", "LFingers", "RFingers", "lhand", "rhand"],
  "goals": [
    {"type": "foot_lock", "name": "left_toe", "frame": "LeftToe"},
    {"type": "foot_lock", "name": "left_ankle", "frame": "LeftAnkle"},
    {"type": "foot_lock", "name": "right_toe", "frame": "RightToe"},
    {"type": "foot_lock", "name": "right_ankle", "frame": "RightAnkle"},
    {"type": "position", "name": "chest_stays", "frame": "Chest", "offset": [0, 0, 0],
     "weight": )"
      << (reach ? 100 : 0) << R"(},
    {"type": "position", "name": "reach", "frame": "RFingers", "weight": )"
      << (reach ? 1 : 0) << R"(, "target": [)" << chest.x() << ", " << chest.y() << ", "
      << chest.z() << "], \"frames\": [" << kReachFrom << R"(, null], "ramp_frames": 30},
    {"type": "posture", "weight": 1e-5},
    {"type": "smoothness", "weight": 1e-5})"
      << collision << "]}";
    return s.str();
  }

  static AnimationResult Run(const std::string& text) {
    auto spec = ParseAnimationSpec(text, "reach.json");
    EXPECT_TRUE(spec.ok()) << spec.error();
    AnimateOptions opt;
    opt.limits = *limits_;
    auto r = AnimateClip(*clip_, spec.value(), opt);
    EXPECT_TRUE(r.ok()) << r.error();
    return r.ok() ? r.value() : AnimationResult{};
  }

  static std::string ErrorOf(const std::string& collision) {
    auto spec = ParseAnimationSpec(GoalText(collision), "reach.json");
    if (!spec.ok()) return spec.error();
    AnimateOptions opt;
    opt.limits = *limits_;
    auto r = AnimateClip(*clip_, spec.value(), opt);
    return r.ok() ? "" : r.error();
  }
};

// The smallest distance between a capsule of one group and one of the other, per frame.
std::vector<double> GroupDistance(const Motion& clip, const FigureSkeleton& fig,
                                  const CollisionModel& model, const std::vector<std::string>& a,
                                  const std::vector<std::string>& b) {
  Kinematics kin(*fig.skeleton);
  std::vector<double> d(clip.num_frames(), 1e9);
  for (int t = kFirst; t <= kLast; ++t) {
    kin.Update(fig.FrameConfiguration(clip, t));
    for (const std::string& x : a) {
      for (const std::string& y : b) {
        d[t] = std::min(d[t], LinkDistance(model, *model.Find(x), *model.Find(y), kin).distance);
      }
    }
  }
  return d;
}

// Largest slide of each locked point over its contacts inside the edited range, on `clip`.
double WorstSlide(const Motion& clip, const AnimationResult& r, const AnimationSpec& spec) {
  const FigureSkeleton fig = MakeFigureSkeleton(clip);
  Kinematics kin(*fig.skeleton);
  double worst = 0.0;
  for (const auto& [g, contacts] : r.contacts) {
    const FrameId f = *fig.skeleton->FindFrame(spec.goals[g].frame);
    for (const ContactInterval& c : contacts) {
      const int a = std::max(c.first, kFirst), b = std::min(c.last, kLast);
      if (a > b) continue;
      kin.Update(fig.FrameConfiguration(clip, a));
      const Eigen::Vector3d p0 = kin.FramePosition(f);
      for (int t = a; t <= b; ++t) {
        kin.Update(fig.FrameConfiguration(clip, t));
        worst = std::max(worst, (kin.FramePosition(f) - p0).norm());
      }
    }
  }
  return worst;
}

TEST_F(AnimateCollisionTest, KeepsTheReachingHandOutOfTheTorso) {
  const std::string collision =
      R"(, {"type": "collision", "name": "bodies", "margin": )" + std::to_string(kMargin) + "}";
  const AnimationResult without = Run(GoalText(""));
  const AnimationResult with = Run(GoalText(collision));
  ASSERT_EQ(static_cast<int>(without.frames.size()), kLast - kFirst + 1);
  ASSERT_EQ(static_cast<int>(with.frames.size()), kLast - kFirst + 1);
  // The capsules and checked pairs, rebuilt as the goal builds them.
  const FigureSkeleton fig = MakeFigureSkeleton(*clip_);
  BoneCapsuleOptions co;
  co.radius_m = limits_->bone_radius_m;
  const BoneCapsules caps = MakeBoneCapsules(*clip_, fig, co);
  std::vector<TouchingPair> touching;
  std::vector<Eigen::VectorXd> source;
  for (int t = kFirst; t <= kLast; ++t) source.push_back(fig.FrameConfiguration(*clip_, t));
  const AllowedCollisionMatrix acm =
      BoneCapsuleAllowedPairs(*fig.skeleton, *caps.model, source, kMargin + 0.005, &touching);
  const std::vector<std::pair<int, int>> checked = acm.CheckedPairs();
  std::cout << "  " << caps.capsules.size() << " capsules on " << caps.model->num_links()
            << " bones, " << checked.size() << " pairs checked, " << touching.size()
            << " closer than the margin + band in some source frame\n";
  ASSERT_GT(checked.size(), 10u);

  // The hand against the torso.
  const std::vector<std::string> hand = {"rhand", "RFingers"}, torso = {"lowerback", "Chest"};
  for (const auto& names : {hand, torso}) {
    for (const std::string& n : names) ASSERT_TRUE(caps.model->Find(n).has_value()) << n;
  }
  for (const std::string& h : hand) {
    for (const std::string& t : torso) {
      EXPECT_FALSE(acm.IsDisabled(*caps.model->Find(h), *caps.model->Find(t))) << h << " " << t;
    }
  }
  const std::vector<double> d_without = GroupDistance(without.clip, fig, *caps.model, hand, torso);
  const std::vector<double> d_with = GroupDistance(with.clip, fig, *caps.model, hand, torso);
  const double min_without =
      *std::min_element(d_without.begin() + kFirst, d_without.begin() + kLast + 1);
  const double min_with = *std::min_element(d_with.begin() + kFirst, d_with.begin() + kLast + 1);
  std::cout << "  hand–torso distance, smallest over the frames: without the goal "
            << 1e3 * min_without << " mm, with it " << 1e3 * min_with << " mm\n";
  EXPECT_LT(min_without, 0.0);               // penetrates
  EXPECT_LT(d_with[kLast], kMargin + 0.01);  // pressed against the torso at the end
  const double tol = 1e-4;                   // the spec's position tolerance

  // Every checked pair keeps the margin in every edited frame of the output.
  Kinematics kin(*fig.skeleton);
  double worst = 1e9;
  std::string worst_pair;
  for (int t = kFirst; t <= kLast; ++t) {
    kin.Update(fig.FrameConfiguration(with.clip, t));
    for (const auto& [a, b] : checked) {
      const double d = LinkDistance(*caps.model, a, b, kin).distance;
      if (d < worst) {
        worst = d;
        worst_pair = caps.model->link(a).link + " / " + caps.model->link(b).link + " at frame " +
                     std::to_string(t);
      }
    }
  }
  std::cout << "  closest checked pair with the goal: " << worst_pair << ", " << 1e3 * worst
            << " mm\n";
  EXPECT_GE(worst, kMargin - tol) << worst_pair;

  // The collision goal is judged met in every frame (its column: the margin's violation).
  const auto col = std::find(with.goal_names.begin(), with.goal_names.end(), "bodies");
  ASSERT_NE(col, with.goal_names.end());
  const size_t gi = col - with.goal_names.begin();
  for (const AnimationFrameStats& f : with.frames) {
    EXPECT_LE(f.goal_error[gi], tol) << "frame " << f.frame << ": " << f.reason;
    EXPECT_NE(f.status, "numerical-failure") << f.frame;
  }

  // The feet stay locked as in foot locking alone (< 1 mm per contact).
  const AnimationResult locking = Run(GoalText("", /*reach=*/false));
  auto spec = ParseAnimationSpec(GoalText(collision), "reach.json");
  ASSERT_TRUE(spec.ok());
  const double slide_locking = WorstSlide(locking.clip, locking, spec.value());
  const double slide_without = WorstSlide(without.clip, without, spec.value());
  const double slide_with = WorstSlide(with.clip, with, spec.value());
  std::cout << "  worst foot slide: foot locking alone " << 1e3 * slide_locking
            << " mm; with the reach, without the collision goal " << 1e3 * slide_without
            << " mm, with it " << 1e3 * slide_with << " mm\n";
  int locked = 0;
  for (const auto& [g, cs] : with.contacts) locked += static_cast<int>(cs.size());
  EXPECT_GT(locked, 0);
  EXPECT_LT(slide_locking, 1e-3);
  EXPECT_LT(slide_with, 1e-3);
  // Time per frame (reported, not asserted).
  for (const AnimationResult* r : {&locking, &without, &with}) {
    std::vector<double> us;
    for (const AnimationFrameStats& f : r->frames) us.push_back(f.solve_cpu_us);
    std::sort(us.begin(), us.end());
    std::cout << "  median solve CPU time " << us[us.size() / 2] << " us, " << r->num_converged()
              << " of " << r->frames.size() << " converged\n";
  }
}

TEST_F(AnimateCollisionTest, BadCollisionGoalsAreOneLineErrors) {
  struct Case {
    const char* goal;
    const char* expect;  // a part of the message
  };
  for (const Case& c : {
           Case{R"(, {"type": "collision", "ignore_pairs": [["LeftHand", "LeftForeArm"]]})",
                "ignore_pairs[0][0]: 'LeftHand' is not a joint of the BVH"},
           Case{R"(, {"type": "collision", "ignore_pairs": [["rhand", "Chest", "Head"]]})",
                "ignore_pairs[0]"},
           Case{R"(, {"type": "collision", "bones": ["Tail"]})", "bones[0]: 'Tail'"},
           Case{R"(, {"type": "collision", "margin": -0.01})", "margin"},
           Case{R"(, {"type": "collision", "smoothing": 0})", "smoothing"},
           Case{R"(, {"type": "collision", "colour": "red"})", "colour"},
           Case{R"(, {"type": "collision", "bones": ["rhand"]})", "no pair"},
       }) {
    const std::string e = ErrorOf(c.goal);
    EXPECT_NE(e.find(c.expect), std::string::npos) << c.goal << "\n  got: " << e;
    EXPECT_EQ(e.rfind("reach.json", 0), 0u) << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
  // A pair of real bones is accepted (and, if both carry capsules, no longer checked).
  EXPECT_EQ(ErrorOf(R"(, {"type": "collision", "bones": ["rhand", "Chest"],
                          "ignore_pairs": [["rhand", "LeftWrist"]]})"),
            "");
}

}  // namespace
}  // namespace ikopt
