// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// The Jacobian-method baselines (jt, pinv, dls, dls-adaptive, sdls): convergence on easy
// targets (a planar two-link arm, small offsets on the Panda, two effectors of a Y tree), the
// classic clamping of joint limits, the null-space posture term, and option checks.
#include "solver/jacobian_methods.h"

#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "objectives/pose_goal.h"
#include "objectives/position_goal.h"
#include "solver/backends.h"
#include "solver/solver.h"
#include "tests/support/test_support.h"

namespace ikopt {
namespace {

const std::vector<std::string> kMethods = {"jt", "pinv", "dls", "dls-adaptive", "sdls"};

JointSpec Revolute(const std::string& name, const std::string& parent, const std::string& child,
                   const Eigen::Vector3d& offset, const Eigen::Vector3d& axis, double lo,
                   double hi) {
  JointSpec j;
  j.name = name;
  j.type = JointType::kRevolute;
  j.parent_link = parent;
  j.child_link = child;
  j.X_PJ.translation() = offset;
  j.axis = axis;
  j.lower = lo;
  j.upper = hi;
  return j;
}

// Planar two-link arm in the xy-plane, links of 1 m and 0.8 m, tip frame "tip".
std::shared_ptr<const Skeleton> TwoLinkArm() {
  SkeletonBuilder b("two_link");
  b.AddLink("base").AddLink("l1").AddLink("l2").AddLink("tip");
  b.AddJoint(Revolute("j1", "base", "l1", {0, 0, 0}, {0, 0, 1}, -3.0, 3.0));
  b.AddJoint(Revolute("j2", "l1", "l2", {1.0, 0, 0}, {0, 0, 1}, -2.5, 2.5));
  JointSpec f;
  f.name = "tip_fixed";
  f.type = JointType::kFixed;
  f.parent_link = "l2";
  f.child_link = "tip";
  f.X_PJ.translation() = Eigen::Vector3d(0.8, 0, 0);
  b.AddJoint(f);
  return std::make_shared<const Skeleton>(b.Build());
}

// A "Y": a trunk of two joints splitting into two arms of two joints each (tips "a", "b").
std::shared_ptr<const Skeleton> YTree() {
  SkeletonBuilder b("y");
  for (const char* l : {"root", "t1", "t2", "a1", "a2", "b1", "b2"}) b.AddLink(l);
  const double kLim = 2.5;
  b.AddJoint(Revolute("t1", "root", "t1", {0, 0, 0}, {0, 0, 1}, -kLim, kLim));
  b.AddJoint(Revolute("t2", "t1", "t2", {0, 0, 0.5}, {0, 1, 0}, -kLim, kLim));
  b.AddJoint(Revolute("a1", "t2", "a1", {0, 0.1, 0.5}, {1, 0, 0}, -kLim, kLim));
  b.AddJoint(Revolute("a2", "a1", "a2", {0, 0, 0.4}, {0, 1, 0}, -kLim, kLim));
  b.AddJoint(Revolute("b1", "t2", "b1", {0, -0.1, 0.5}, {1, 0, 0}, -kLim, kLim));
  b.AddJoint(Revolute("b2", "b1", "b2", {0, 0, 0.4}, {0, 1, 0}, -kLim, kLim));
  b.AddFrame("a", "a2", Eigen::Isometry3d(Eigen::Translation3d(0, 0, 0.4)));
  b.AddFrame("b", "b2", Eigen::Isometry3d(Eigen::Translation3d(0, 0, 0.4)));
  return std::make_shared<const Skeleton>(b.Build());
}

SolverOptions NoRestarts(int iterations) {
  SolverOptions o;
  o.max_restarts = 0;
  o.max_iterations = iterations;
  return o;
}

TEST(JacobianMethods, RegisteredAndClampLimits) {
  for (const std::string& n : kMethods) {
    SCOPED_TRACE(n);
    auto local = MakeLocalSolver(n);
    ASSERT_NE(local, nullptr);
    EXPECT_EQ(local->name(), n);
    EXPECT_TRUE(local->clamps_limits());
    ASSERT_NE(MakeSolver(n), nullptr);
    const auto names = SolverNames();
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end());
  }
}

TEST(JacobianMethods, ConvergeOnPlanarTwoLinkArm) {
  const auto sk = TwoLinkArm();
  const FrameId tip = sk->GetFrame("tip");
  Kinematics kin(*sk);
  kin.Update(Eigen::Vector2d(0.6, 1.1));
  const Eigen::Vector3d p_target = kin.FramePosition(tip);
  for (const std::string& n : kMethods) {
    SCOPED_TRACE(n);
    Problem problem(sk);
    problem.AddGoal(std::make_shared<PositionGoal>(*sk, tip, p_target));
    problem.set_seed(Eigen::Vector2d(0.3, 0.7));
    const SolveResult res = MakeSolver(n)->Solve(problem, NoRestarts(n == "jt" ? 5000 : 200));
    EXPECT_TRUE(res.converged()) << res.message;
    kin.Update(res.q);
    EXPECT_LT((kin.FramePosition(tip) - p_target).norm(), 1e-5);
    EXPECT_EQ(problem.bounds().Violation(res.q), 0.0);
  }
}

TEST(JacobianMethods, ConvergeOnSmallPoseOffsetsOnPanda) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  const auto sk = std::make_shared<const Skeleton>(testing::LoadModel("panda/panda.urdf"));
  const FrameId tip = sk->GetFrame("panda_link8");
  Kinematics kin(*sk);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> offset(-0.1, 0.1);
  for (int trial = 0; trial < 3; ++trial) {
    Eigen::VectorXd q_target = sk->MidConfiguration();
    for (int i = 0; i < 7; ++i) q_target[i] += offset(rng);
    kin.Update(q_target);
    const Eigen::Isometry3d X_WT = kin.FramePose(tip);
    for (const std::string& n : kMethods) {
      SCOPED_TRACE(n + " trial " + std::to_string(trial));
      Problem problem(sk);
      problem.AddGoal(std::make_shared<PoseGoal>(*sk, tip, X_WT));
      problem.bounds().Lock(*sk, "panda_finger_joint1", 0.0);
      const SolveResult res = MakeSolver(n)->Solve(problem, NoRestarts(n == "jt" ? 20000 : 300));
      EXPECT_TRUE(res.converged()) << res.message;
      kin.Update(res.q);
      const Eigen::Isometry3d X_WE = kin.FramePose(tip);
      EXPECT_LT((X_WE.translation() - X_WT.translation()).norm(), 1e-5);
      EXPECT_LT(Eigen::AngleAxisd(X_WT.linear().transpose() * X_WE.linear()).angle(), 1e-5);
      EXPECT_EQ(problem.bounds().Violation(res.q), 0.0);
    }
  }
}

TEST(JacobianMethods, SolveTwoEffectorsOfATreeAtOnce) {
  const auto sk = YTree();
  const FrameId a = sk->GetFrame("a"), b = sk->GetFrame("b");
  Kinematics kin(*sk);
  Eigen::VectorXd q_target(6);
  q_target << 0.2, 0.3, -0.4, 0.5, 0.3, -0.2;
  kin.Update(q_target);
  const Eigen::Vector3d p_a = kin.FramePosition(a), p_b = kin.FramePosition(b);
  for (const std::string& n : kMethods) {
    SCOPED_TRACE(n);
    Problem problem(sk);
    problem.AddGoal(std::make_shared<PositionGoal>(*sk, a, p_a));
    problem.AddGoal(std::make_shared<PositionGoal>(*sk, b, p_b));
    Eigen::VectorXd seed(6);
    seed << 0.1, 0.2, -0.2, 0.3, 0.2, -0.1;
    problem.set_seed(seed);
    const SolveResult res = MakeSolver(n)->Solve(problem, NoRestarts(n == "jt" ? 20000 : 300));
    EXPECT_TRUE(res.converged()) << res.message;
    kin.Update(res.q);
    EXPECT_LT((kin.FramePosition(a) - p_a).norm(), 1e-5);
    EXPECT_LT((kin.FramePosition(b) - p_b).norm(), 1e-5);
  }
}

TEST(JacobianMethods, ClampingKeepsAnswersInsideTheLimits) {
  // Target reached only with j2 = 2.9 > its upper limit 2.5: the answer is clamped, in bounds,
  // and not reported as converged.
  const auto sk = TwoLinkArm();
  const FrameId tip = sk->GetFrame("tip");
  Kinematics kin(*sk);
  kin.Update(Eigen::Vector2d(0.0, 2.9));
  const Eigen::Vector3d p_target = kin.FramePosition(tip);
  for (const std::string& n : kMethods) {
    SCOPED_TRACE(n);
    Problem problem(sk);
    problem.AddGoal(std::make_shared<PositionGoal>(*sk, tip, p_target));
    problem.set_seed(Eigen::Vector2d(0.0, 2.0));
    const SolveResult res = MakeSolver(n)->Solve(problem, NoRestarts(300));
    EXPECT_FALSE(res.converged());
    EXPECT_EQ(problem.bounds().Violation(res.q), 0.0);
    EXPECT_LE(res.q[1], 2.5);
  }
}

TEST(JacobianMethods, NullSpaceTermKeepsTheRedundantArmNearItsRestPose) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  // Panda, position-only goal: 4 redundant DOF. With the posture term the answer stays closer
  // to the seed (the rest pose) than without it; both reach the target.
  const auto sk = std::make_shared<const Skeleton>(testing::LoadModel("panda/panda.urdf"));
  const FrameId tip = sk->GetFrame("panda_link8");
  Kinematics kin(*sk);
  Eigen::VectorXd q_target = sk->MidConfiguration();
  q_target.head(7) += (Eigen::VectorXd(7) << 0.4, -0.3, 0.5, 0.3, -0.4, 0.3, 0.2).finished();
  kin.Update(q_target);
  const Eigen::Vector3d p_target = kin.FramePosition(tip);
  Problem problem(sk);
  problem.AddGoal(std::make_shared<PositionGoal>(*sk, tip, p_target));
  problem.bounds().Lock(*sk, "panda_finger_joint1", 0.0);
  double distance[2];
  for (int with = 0; with < 2; ++with) {
    JacobianMethodOptions jo;
    jo.null_space_gain = with ? 0.5 : 0.0;
    Solver solver(std::make_unique<JacobianMethodSolver>(JacobianMethod::kPseudoInverse, jo));
    const SolveResult res = solver.Solve(problem, NoRestarts(500));
    ASSERT_TRUE(res.converged()) << res.message;
    distance[with] = (res.q - problem.seed()).norm();
  }
  EXPECT_LT(distance[1], distance[0]);
}

TEST(JacobianMethods, RejectsBadOptionsNamingTheField) {
  JacobianMethodOptions o;
  o.damping = 0.0;
  try {
    JacobianMethodSolver s(JacobianMethod::kDampedLeastSquares, o);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("damping"), std::string::npos);
  }
  o = {};
  o.null_space_gain = -1.0;
  EXPECT_THROW(JacobianMethodSolver(JacobianMethod::kPseudoInverse, o), std::invalid_argument);
  o = {};
  o.max_joint_step = std::nan("");
  EXPECT_THROW(JacobianMethodSolver(JacobianMethod::kSelectiveDamping, o), std::invalid_argument);
}

}  // namespace
}  // namespace ikopt
