// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Closed-form planar two-link IK: both branches reach the target (checked by an independent
// planar FK and through Skeleton + Kinematics), workspace bounds and degenerate cases are
// reported, bad arguments throw.
#include "skeleton/two_link.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "skeleton/kinematics.h"

namespace ikopt {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Independent planar FK (written out, not TwoLinkForward).
Eigen::Vector2d PlanarTip(double L1, double L2, double t1, double t2) {
  const Eigen::Vector2d elbow(L1 * std::cos(t1), L1 * std::sin(t1));
  return elbow + Eigen::Vector2d(L2 * std::cos(t1 + t2), L2 * std::sin(t1 + t2));
}

Eigen::Vector3d SkeletonTip(const Skeleton& sk, const TwoLinkAngles& a) {
  Kinematics kin(sk);
  kin.Update(Eigen::Vector2d(a.theta1, a.theta2));
  return kin.FramePosition(sk.GetFrame("tip"));
}

double AngleDistance(double a, double b) { return std::abs(std::remainder(a - b, 2 * kPi)); }

TEST(TwoLink, BothBranchesReachRandomTargets) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> length(0.1, 2.0), angle(-kPi, kPi);
  double worst_planar = 0.0, worst_skeleton = 0.0, worst_branch = 0.0;
  for (int trial = 0; trial < 2000; ++trial) {
    const double L1 = length(rng), L2 = length(rng);
    const double t1 = angle(rng), t2 = angle(rng);
    const Eigen::Vector2d target = PlanarTip(L1, L2, t1, t2);
    const TwoLinkSolution sol = SolveTwoLink(L1, L2, target);
    ASSERT_TRUE(sol.reachable()) << TwoLinkStatusName(sol.status);
    const Skeleton sk = MakePlanarTwoLinkSkeleton(L1, L2);
    for (const TwoLinkAngles& a : sol.branches) {
      worst_planar =
          std::max(worst_planar, (PlanarTip(L1, L2, a.theta1, a.theta2) - target).norm());
      const Eigen::Vector3d p = SkeletonTip(sk, a);
      worst_skeleton =
          std::max(worst_skeleton, (p - Eigen::Vector3d(target.x(), target.y(), 0)).norm());
      EXPECT_GT(a.theta1, -kPi);
      EXPECT_LE(a.theta1, kPi);
    }
    EXPECT_GE(sol.branches[0].theta2, 0.0);
    EXPECT_LE(sol.branches[1].theta2, 0.0);
    // The angles the target was made from are one of the two branches.
    const int b = t2 >= 0 ? 0 : 1;
    if (sol.status == TwoLinkStatus::kTwoSolutions && std::abs(std::sin(t2)) > 1e-3) {
      worst_branch = std::max({worst_branch, AngleDistance(sol.branches[b].theta1, t1),
                               AngleDistance(sol.branches[b].theta2, t2)});
    }
  }
  EXPECT_LT(worst_planar, 1e-12);
  EXPECT_LT(worst_skeleton, 1e-12);
  EXPECT_LT(worst_branch, 1e-9);
}

TEST(TwoLink, BranchesAreDistinctInsideTheWorkspace) {
  const TwoLinkSolution sol = SolveTwoLink(1.0, 0.5, Eigen::Vector2d(0.9, 0.6));
  EXPECT_EQ(sol.status, TwoLinkStatus::kTwoSolutions);
  EXPECT_GT(sol.branches[0].theta2, 0.1);
  EXPECT_LT(sol.branches[1].theta2, -0.1);
  EXPECT_NEAR(sol.branches[0].theta2, -sol.branches[1].theta2, 1e-15);
}

TEST(TwoLink, WorkspaceBoundariesGiveOneSolution) {
  // Stretched (r = L1 + L2) and folded (r = L1 − L2) targets, computed by FK.
  for (double heading : {0.0, 0.7, -2.5, kPi}) {
    const Eigen::Vector2d stretched = PlanarTip(1.5, 0.7, heading, 0.0);
    const TwoLinkSolution s = SolveTwoLink(1.5, 0.7, stretched);
    EXPECT_EQ(s.status, TwoLinkStatus::kOneSolution);
    for (const TwoLinkAngles& a : s.branches) {
      EXPECT_LT((PlanarTip(1.5, 0.7, a.theta1, a.theta2) - stretched).norm(), 1e-12);
      EXPECT_LT(AngleDistance(a.theta2, 0.0), 1e-6);
    }
    const Eigen::Vector2d folded = PlanarTip(1.5, 0.7, heading, kPi);
    const TwoLinkSolution f = SolveTwoLink(1.5, 0.7, folded);
    EXPECT_EQ(f.status, TwoLinkStatus::kOneSolution);
    for (const TwoLinkAngles& a : f.branches) {
      EXPECT_LT((PlanarTip(1.5, 0.7, a.theta1, a.theta2) - folded).norm(), 1e-12);
      EXPECT_LT(AngleDistance(a.theta2, kPi), 1e-6);
    }
  }
}

TEST(TwoLink, UnreachableTargetsAreReportedWithTheClosestPose) {
  // Too far: the stretched arm points at the target.
  const Eigen::Vector2d far(2.0, -3.0);
  const TwoLinkSolution s = SolveTwoLink(1.0, 0.5, far);
  EXPECT_EQ(s.status, TwoLinkStatus::kTooFar);
  EXPECT_FALSE(s.reachable());
  for (const TwoLinkAngles& a : s.branches) {
    const Eigen::Vector2d tip = PlanarTip(1.0, 0.5, a.theta1, a.theta2);
    EXPECT_NEAR(tip.norm(), 1.5, 1e-12);
    EXPECT_LT((tip.normalized() - far.normalized()).norm(), 1e-12);
  }
  // Too close: r < |L1 − L2|, the folded arm points at the target (both orders of lengths).
  for (auto [L1, L2] : {std::pair{1.0, 0.5}, std::pair{0.5, 1.0}}) {
    const Eigen::Vector2d near(-0.1, 0.2);
    const TwoLinkSolution c = SolveTwoLink(L1, L2, near);
    EXPECT_EQ(c.status, TwoLinkStatus::kTooClose);
    EXPECT_FALSE(c.reachable());
    const Eigen::Vector2d tip = PlanarTip(L1, L2, c.branches[0].theta1, c.branches[0].theta2);
    EXPECT_NEAR(tip.norm(), 0.5, 1e-12);
    EXPECT_LT((tip.normalized() - near.normalized()).norm(), 1e-12);
  }
  // The origin is too close unless the links are equal.
  EXPECT_EQ(SolveTwoLink(1.0, 0.5, Eigen::Vector2d::Zero()).status, TwoLinkStatus::kTooClose);
  // Just outside the bound (beyond the tolerance) is unreachable.
  EXPECT_EQ(SolveTwoLink(1.0, 0.5, Eigen::Vector2d(1.5 + 1e-9, 0)).status, TwoLinkStatus::kTooFar);
}

TEST(TwoLink, OriginWithEqualLinksIsDegenerate) {
  const TwoLinkSolution s = SolveTwoLink(0.8, 0.8, Eigen::Vector2d::Zero());
  EXPECT_EQ(s.status, TwoLinkStatus::kDegenerate);
  EXPECT_TRUE(s.reachable());
  for (const TwoLinkAngles& a : s.branches) {
    EXPECT_LT(PlanarTip(0.8, 0.8, a.theta1, a.theta2).norm(), 1e-15);
  }
  EXPECT_STREQ(TwoLinkStatusName(s.status), "degenerate");
}

TEST(TwoLink, ForwardMatchesPlanarFk) {
  const TwoLinkAngles a{0.3, -1.2};
  EXPECT_LT((TwoLinkForward(1.1, 0.4, a) - PlanarTip(1.1, 0.4, 0.3, -1.2)).norm(), 1e-15);
}

TEST(TwoLink, SkeletonHasTheDocumentedLayout) {
  const Skeleton sk = MakePlanarTwoLinkSkeleton(1.0, 0.5);
  ASSERT_EQ(sk.num_dofs(), 2);
  EXPECT_EQ(sk.dof_name(0), "joint1");
  EXPECT_EQ(sk.dof_name(1), "joint2");
  EXPECT_TRUE(std::isinf(sk.lower_limits()[0]) && std::isinf(sk.upper_limits()[1]));
  EXPECT_TRUE(sk.FindFrame("base") && sk.FindFrame("link1") && sk.FindFrame("link2"));
  // Zero pose: tip at (L1 + L2, 0, 0); 90° at joint 1: tip at (0, L1 + L2, 0).
  EXPECT_LT((SkeletonTip(sk, {0, 0}) - Eigen::Vector3d(1.5, 0, 0)).norm(), 1e-15);
  EXPECT_LT((SkeletonTip(sk, {kPi / 2, 0}) - Eigen::Vector3d(0, 1.5, 0)).norm(), 1e-15);
  EXPECT_LT((SkeletonTip(sk, {0, kPi / 2}) - Eigen::Vector3d(1.0, 0.5, 0)).norm(), 1e-15);
}

TEST(TwoLink, BadArgumentsThrowNamingTheField) {
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  for (double bad : {0.0, -1.0, nan, inf}) {
    try {
      (void)SolveTwoLink(bad, 1.0, Eigen::Vector2d(1, 0));
      ADD_FAILURE() << "L1 = " << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("L1"), std::string::npos) << e.what();
    }
    try {
      (void)MakePlanarTwoLinkSkeleton(1.0, bad);
      ADD_FAILURE() << "L2 = " << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("L2"), std::string::npos) << e.what();
    }
    EXPECT_THROW((void)TwoLinkForward(bad, 1.0, {}), std::invalid_argument);
  }
  EXPECT_THROW((void)SolveTwoLink(1, 1, Eigen::Vector2d(nan, 0)), std::invalid_argument);
  EXPECT_THROW((void)SolveTwoLink(1, 1, Eigen::Vector2d(1, 0), -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace ikopt
