// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Bone capsules (character/bone_capsules.h) on a small hand-made figure: one capsule per bone
// (child joint or End Site), none for zero-length bones, each core running from its joint to the
// child as forward kinematics places them at random configurations; radii from a limits file
// ("radius", io/bvh_limits.h) or the default fraction of the length with its minimum; errors for
// bad radii; the pair rule (adjacent, touching in the reference pose, the rest checked).
#include "character/bone_capsules.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "character/figure.h"
#include "collision/link_distance.h"
#include "io/bvh_limits.h"
#include "skeleton/kinematics.h"

namespace ikopt {
namespace {

// root "pelvis" (floating) with children "spine" (at the root's own origin: a zero-length bone
// from pelvis) and "leg" (0.1 m to the side); spine → "chest" (0.5 m up) with an End Site
// 0.05 m further; leg → "shin" (0.4 m down); shin has an End Site 0.03 m forward.
Motion SmallFigure() {
  Motion m;
  auto add = [&m](const std::string& name, int parent, const Eigen::Vector3d& offset,
                  std::vector<MotionChannel> channels) {
    MotionJoint j;
    j.name = name;
    j.parent = parent;
    j.offset_m = offset;
    j.channels = std::move(channels);
    j.first_channel = m.num_channels();
    m.joints.push_back(j);
  };
  using C = MotionChannel;
  const std::vector<C> rot = {C::kZrotation, C::kXrotation, C::kYrotation};
  add("pelvis", -1, Eigen::Vector3d(0, 1, 0),
      {C::kXposition, C::kYposition, C::kZposition, C::kZrotation, C::kXrotation, C::kYrotation});
  add("spine", 0, Eigen::Vector3d::Zero(), rot);
  add("chest", 1, Eigen::Vector3d(0, 0.5, 0), rot);
  m.joints.back().end_m = Eigen::Vector3d(0, 0.05, 0);
  add("leg", 0, Eigen::Vector3d(0.1, 0, 0), rot);
  add("shin", 3, Eigen::Vector3d(0, -0.4, 0), rot);
  m.joints.back().end_m = Eigen::Vector3d(0, 0, 0.03);
  m.values = Eigen::MatrixXd::Zero(2, m.num_channels());
  m.values.row(1).setConstant(0.3);
  return m;
}

const BoneCapsule* Find(const BoneCapsules& caps, const std::string& bone,
                        const std::string& child) {
  for (const BoneCapsule& c : caps.capsules) {
    if (c.bone == bone && c.child == child) return &c;
  }
  return nullptr;
}

TEST(BoneCapsules, OneCapsulePerBoneWithDefaultRadius) {
  const Motion clip = SmallFigure();
  const FigureSkeleton fig = MakeFigureSkeleton(clip);
  BoneCapsuleOptions opt;
  const BoneCapsules caps = MakeBoneCapsules(clip, fig, opt);
  // pelvis → leg (0.1), spine → chest (0.5), chest → End Site (0.05), leg → shin (0.4),
  // shin → End Site (0.03); pelvis → spine has length 0: no capsule.
  ASSERT_EQ(caps.capsules.size(), 5u);
  EXPECT_EQ(Find(caps, "pelvis", "spine"), nullptr);
  for (const BoneCapsule& c : caps.capsules) {
    const double expected = std::max(opt.min_radius_m, opt.default_radius_fraction * c.p_J1.norm());
    EXPECT_DOUBLE_EQ(c.radius, expected) << c.bone << " -> " << c.child;
    EXPECT_DOUBLE_EQ(c.length, c.p_J1.norm());
    EXPECT_FALSE(c.radius_given);
  }
  // The minimum applies to the short End Site bones (0.15 × 0.03 m < 1 cm).
  ASSERT_NE(Find(caps, "shin", "shin_end"), nullptr);
  EXPECT_DOUBLE_EQ(Find(caps, "shin", "shin_end")->radius, opt.min_radius_m);
  EXPECT_GT(Find(caps, "leg", "shin")->radius, opt.min_radius_m);
  // One link entry per bone that carries a capsule, named as the joint.
  EXPECT_EQ(caps.model->num_links(), 5);  // pelvis, spine, chest, leg, shin
}

// Each capsule's core, placed by forward kinematics, runs from its joint's origin to its
// child's (joint origin or End Site), at random configurations.
TEST(BoneCapsules, CoresFollowTheBonesUnderForwardKinematics) {
  const Motion clip = SmallFigure();
  const FigureSkeleton fig = MakeFigureSkeleton(clip);
  const Skeleton& sk = *fig.skeleton;
  const BoneCapsules caps = MakeBoneCapsules(clip, fig);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  Kinematics kin(sk);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd q(sk.num_dofs());
    for (int d = 0; d < q.size(); ++d) q[d] = u(rng);
    kin.Update(q);
    for (int l = 0; l < caps.model->num_links(); ++l) {
      const LinkGeometry& link = caps.model->link(l);
      const std::vector<Eigen::Isometry3d> X_WS = ShapePoses(*caps.model, l, kin);
      for (size_t s = 0; s < link.shapes.size(); ++s) {
        const Shape& shape = link.shapes[s].shape;
        ASSERT_EQ(shape.type(), ShapeType::kCapsule);
        const Eigen::Vector3d a = X_WS[s] * Eigen::Vector3d(0, 0, -shape.half_length());
        const Eigen::Vector3d b = X_WS[s] * Eigen::Vector3d(0, 0, shape.half_length());
        const Eigen::Vector3d p_joint = kin.FramePosition(*sk.FindFrame(link.link));
        // The child: the capsule list holds it, in the same order as the shapes of the link.
        std::vector<const BoneCapsule*> mine;
        for (const BoneCapsule& c : caps.capsules) {
          if (c.bone == link.link) mine.push_back(&c);
        }
        ASSERT_EQ(mine.size(), link.shapes.size());
        const Eigen::Vector3d p_child = kin.FramePosition(*sk.FindFrame(mine[s]->child));
        EXPECT_LT((a - p_joint).norm(), 1e-12) << link.link;
        EXPECT_LT((b - p_child).norm(), 1e-12) << link.link << " -> " << mine[s]->child;
        EXPECT_DOUBLE_EQ(shape.radius(), mine[s]->radius);
      }
    }
  }
}

TEST(BoneCapsules, RadiusFromTheLimitsFile) {
  const Motion clip = SmallFigure();
  const FigureSkeleton fig = MakeFigureSkeleton(clip);
  const auto lim = ParseBvhLimits(
      R"({"spine": {"Xrotation": [-30, 30], "radius": 0.12}, "shin": {"radius": 0}})", "lim.json",
      clip);
  ASSERT_TRUE(lim.ok()) << lim.error();
  ASSERT_EQ(lim->bone_radius_m.size(), 2u);
  EXPECT_EQ(lim->bone_radius_m.at("spine"), 0.12);
  EXPECT_EQ(lim->limits.size(), 1u);  // the radius is not a channel limit
  BoneCapsuleOptions opt;
  opt.radius_m = lim->bone_radius_m;
  const BoneCapsules caps = MakeBoneCapsules(clip, fig, opt);
  const BoneCapsule* spine = Find(caps, "spine", "chest");
  ASSERT_NE(spine, nullptr);
  EXPECT_EQ(spine->radius, 0.12);
  EXPECT_TRUE(spine->radius_given);
  // Radius 0: the bone carries no capsule.
  EXPECT_EQ(Find(caps, "shin", "shin_end"), nullptr);
  EXPECT_FALSE(caps.model->Find("shin").has_value());
  // Bones not named keep the default.
  EXPECT_DOUBLE_EQ(Find(caps, "leg", "shin")->radius, 0.15 * 0.4);
}

TEST(BoneCapsules, BadRadiusIsAOneLineErrorNamingFileAndField) {
  const Motion clip = SmallFigure();
  for (const char* bad : {"-0.1", "\"thick\"", "null", "[0.1]", "1e999"}) {
    const std::string text = std::string("{\n  \"chest\": {\"radius\": ") + bad + "}\n}";
    const auto lim = ParseBvhLimits(text, "lim.json", clip);
    ASSERT_FALSE(lim.ok()) << bad;
    EXPECT_EQ(lim.error().find('\n'), std::string::npos) << lim.error();
    EXPECT_EQ(lim.error().rfind("lim.json:", 0), 0u) << lim.error();
    if (std::string(bad) != "1e999") {  // out of range is refused by the JSON layer itself
      EXPECT_NE(lim.error().find("chest.radius"), std::string::npos) << lim.error();
    }
  }
  // The builder's own checks (options made in code).
  const FigureSkeleton fig = MakeFigureSkeleton(clip);
  BoneCapsuleOptions opt;
  opt.radius_m["chest"] = -1.0;
  EXPECT_THROW(MakeBoneCapsules(clip, fig, opt), std::invalid_argument);
  opt.radius_m = {{"nose", 0.1}};
  try {
    MakeBoneCapsules(clip, fig, opt);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'nose'"), std::string::npos) << e.what();
  }
  opt.radius_m.clear();
  opt.bones = {"chest", "tail"};
  EXPECT_THROW(MakeBoneCapsules(clip, fig, opt), std::invalid_argument);
}

TEST(BoneCapsules, BonesRestrictsTheCapsules) {
  const Motion clip = SmallFigure();
  const FigureSkeleton fig = MakeFigureSkeleton(clip);
  BoneCapsuleOptions opt;
  opt.bones = {"spine", "shin"};
  const BoneCapsules caps = MakeBoneCapsules(clip, fig, opt);
  EXPECT_EQ(caps.model->num_links(), 2);
  for (const BoneCapsule& c : caps.capsules) {
    EXPECT_TRUE(c.bone == "spine" || c.bone == "shin") << c.bone;
  }
}

// Adjacent bones are not checked; bones closer than the clearance in a reference pose are
// not checked (listed, with their distance as measured); every other pair is.
TEST(BoneCapsules, PairRule) {
  const Motion clip = SmallFigure();
  const FigureSkeleton fig = MakeFigureSkeleton(clip);
  const Skeleton& sk = *fig.skeleton;
  const BoneCapsules caps = MakeBoneCapsules(clip, fig);
  const CollisionModel& model = *caps.model;
  const Eigen::VectorXd q0 = fig.FrameConfiguration(clip, 0);
  std::vector<TouchingPair> touching;
  const double clearance = 0.02;
  const AllowedCollisionMatrix acm = BoneCapsuleAllowedPairs(sk, model, {q0}, clearance, &touching);
  Kinematics kin(sk);
  kin.Update(q0);
  const auto idx = [&model](const std::string& n) { return *model.Find(n); };
  // spine (0.5 m up from the pelvis) and pelvis (its capsule to the leg) meet at the root:
  // parent and child, adjacent.
  EXPECT_EQ(acm.Reason(idx("pelvis"), idx("spine")), DisableReason::kAdjacent);
  EXPECT_EQ(acm.Reason(idx("leg"), idx("shin")), DisableReason::kAdjacent);
  // Every pair is either disabled or, in the reference pose, at least the clearance apart; the
  // touching ones are exactly the non-adjacent pairs closer than that.
  for (int a = 0; a < model.num_links(); ++a) {
    for (int b = a + 1; b < model.num_links(); ++b) {
      const double d = LinkDistance(model, a, b, kin).distance;
      const auto reason = acm.Reason(a, b);
      if (!reason) {
        EXPECT_GE(d, clearance) << model.link(a).link << " / " << model.link(b).link;
      } else if (*reason == DisableReason::kUser) {
        EXPECT_LT(d, clearance);
        bool listed = false;
        for (const TouchingPair& t : touching) {
          listed |= t.a == model.link(a).link && t.b == model.link(b).link && t.distance == d;
        }
        EXPECT_TRUE(listed) << model.link(a).link << " / " << model.link(b).link;
      }
    }
  }
  // pelvis → leg runs 0.1 m sideways from the root, spine starts at the root: they touch
  // there (siblings, not adjacent), so they are not checked.
  EXPECT_EQ(acm.Reason(idx("spine"), idx("leg")), DisableReason::kUser);
  // The chest's End Site bone and the shin are far apart: checked.
  EXPECT_FALSE(acm.IsDisabled(idx("chest"), idx("shin")));
  EXPECT_THROW(BoneCapsuleAllowedPairs(sk, model, {q0, Eigen::VectorXd::Zero(3)}, clearance),
               std::invalid_argument);

  // A second reference pose that turns the spine upside down and swings the shin under the
  // pelvis, into the spine's capsule: that pair is no longer checked either (the rule is the
  // union over the poses), and every pair checked with both poses was checked with the first.
  Eigen::VectorXd q1 = q0;
  q1[*sk.FindDof("spine_Xrotation")] = M_PI;
  q1[*sk.FindDof("leg_Zrotation")] = std::asin(-0.25);  // shin origin under the root
  kin.Update(q1);
  const double d_fold = LinkDistance(model, idx("spine"), idx("shin"), kin).distance;
  EXPECT_LT(d_fold, 0.0);
  EXPECT_FALSE(acm.IsDisabled(idx("spine"), idx("shin")));
  std::vector<TouchingPair> touching2;
  const AllowedCollisionMatrix acm2 =
      BoneCapsuleAllowedPairs(sk, model, {q0, q1}, clearance, &touching2);
  for (const auto& [a, b] : acm2.CheckedPairs()) EXPECT_FALSE(acm.IsDisabled(a, b));
  EXPECT_EQ(acm2.Reason(idx("spine"), idx("shin")), DisableReason::kUser);
  bool listed = false;
  for (const TouchingPair& t : touching2) {
    listed |= t.a == "spine" && t.b == "shin" && t.pose == 1 && t.distance == d_fold;
  }
  EXPECT_TRUE(listed);
  for (const TouchingPair& t : touching2) EXPECT_LT(t.distance, clearance);
}

}  // namespace
}  // namespace ikopt
