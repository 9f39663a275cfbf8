// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// CeresSolver specifics: the equality manifold (held exactly, bounds kept on the independent
// joints, clear refusal when the eliminated joints would need bounds), unsupported
// constraints, the Huber loss, dogleg, the iteration/evaluation budgets, and the convergence
// of one attempt from a singular start on Buss & Kim's Y trees (the damping of docs/benchmarks.md,
// "Scaling study").
#include "solver/ceres_solver.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "bench/scaling.h"
#include "objectives/pose_goal.h"
#include "objectives/position_goal.h"
#include "skeleton/kinematics.h"
#include "solver/solver.h"
#include "tests/support/test_support.h"

namespace ikopt {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::shared_ptr<const Skeleton> Panda() {
  static const auto sk = std::make_shared<const Skeleton>(testing::LoadModel("panda/panda.urdf"));
  return sk;
}

// A Panda problem with the fingers locked and a position goal for panda_link8 at p_WT.
Problem PandaPositionProblem(const Eigen::Vector3d& p_WT) {
  auto sk = Panda();
  Problem p(sk);
  p.bounds().Lock(*sk, "panda_finger_joint1", 0.02);
  p.AddGoal(std::make_shared<PositionGoal>(*sk, sk->GetFrame("panda_link8"), p_WT));
  return p;
}

bool WithinBounds(const Problem& p, const Eigen::VectorXd& q) {
  return p.bounds().Violation(q) == 0.0;
}

TEST(CeresSolver, EqualityOnUnboundedJointIsHeldExactlyWhileOtherBoundsHold) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  auto sk = Panda();
  const Eigen::Vector3d target(0.4, 0.2, 0.5);
  Problem p = PandaPositionProblem(target);
  // joint 3 unbounded: the manifold can eliminate it; joint 1 keeps its limits.
  p.bounds().Set(*sk, "panda_joint3", -kInf, kInf);
  const int j1 = sk->GetDof("panda_joint1"), j3 = sk->GetDof("panda_joint3");
  const SolveResult free_res = MakeSolver("ceres")->Solve(p, SolverOptions());
  ASSERT_TRUE(free_res.converged()) << free_res.message;
  // A relation the unconstrained answer violates by 0.5 rad.
  const double rhs = free_res.q[j1] - free_res.q[j3] + 0.5;
  p.linear_constraints().Add(*sk, "couple13", {"panda_joint1", "panda_joint3"}, {1.0, -1.0},
                             LinearConstraint::Sense::kEqual, rhs);
  ASSERT_GT(p.linear_constraints().MaxViolation(free_res.q), 0.4);
  for (const char* name : {"ceres", "ceres-dogleg"}) {
    SCOPED_TRACE(name);
    const SolveResult res = MakeSolver(name)->Solve(p, SolverOptions());
    ASSERT_TRUE(res.converged()) << res.message;
    EXPECT_LE(std::abs(res.q[j1] - res.q[j3] - rhs), 1e-9);
    EXPECT_TRUE(WithinBounds(p, res.q));
    Kinematics kin(*sk);
    kin.Update(res.q);
    EXPECT_LT((kin.FramePosition(sk->GetFrame("panda_link8")) - target).norm(), 1e-5);
  }
}

TEST(CeresSolver, TwoEqualitiesWithBoundedJointsOnTheIndependentSide) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  auto sk = Panda();
  const Eigen::Vector3d target(0.3, -0.3, 0.6);
  Problem p = PandaPositionProblem(target);
  p.bounds().Set(*sk, "panda_joint5", -kInf, kInf);
  p.bounds().Set(*sk, "panda_joint7", -kInf, kInf);
  // θ5 = 0.5 θ2 + 0.1, θ7 + 2 θ6 = 1 (θ2, θ6 bounded, θ5, θ7 unbounded).
  p.linear_constraints().Add(*sk, "a", {"panda_joint5", "panda_joint2"}, {1.0, -0.5},
                             LinearConstraint::Sense::kEqual, 0.1);
  p.linear_constraints().Add(*sk, "b", {"panda_joint7", "panda_joint6"}, {1.0, 2.0},
                             LinearConstraint::Sense::kEqual, 1.0);
  const SolveResult res = MakeSolver("ceres")->Solve(p, SolverOptions());
  ASSERT_TRUE(res.converged()) << res.message;
  EXPECT_LE(p.linear_constraints().MaxViolation(res.q), 1e-9);
  EXPECT_TRUE(WithinBounds(p, res.q));
}

TEST(CeresSolver, EqualityOnBoundedJointsOnlyIsRefusedPointingToNlopt) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  auto sk = Panda();
  Problem p = PandaPositionProblem(Eigen::Vector3d(0.4, 0.2, 0.5));
  p.linear_constraints().Add(*sk, "couple13", {"panda_joint1", "panda_joint3"}, {1.0, -1.0},
                             LinearConstraint::Sense::kEqual, 0.2);
  const SolveResult res = MakeSolver("ceres")->Solve(p, SolverOptions());
  EXPECT_EQ(res.status, SolveStatus::kInvalidInput);
  EXPECT_NE(res.message.find("couple13"), std::string::npos) << res.message;
  EXPECT_NE(res.message.find("nlopt"), std::string::npos) << res.message;
  EXPECT_NE(res.message.find("ceres"), std::string::npos) << res.message;
  EXPECT_EQ(res.q, p.seed());
}

TEST(CeresSolver, InequalityAndHardGoalAreRefused) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  auto sk = Panda();
  {
    Problem p = PandaPositionProblem(Eigen::Vector3d(0.4, 0.2, 0.5));
    p.linear_constraints().Add(*sk, "le", {"panda_joint1"}, {1.0},
                               LinearConstraint::Sense::kLessEqual, 0.2);
    const SolveResult res = MakeSolver("ceres")->Solve(p, SolverOptions());
    EXPECT_EQ(res.status, SolveStatus::kInvalidInput);
    EXPECT_NE(res.message.find("inequality"), std::string::npos) << res.message;
    EXPECT_NE(res.message.find("nlopt"), std::string::npos) << res.message;
  }
  {
    Problem p = PandaPositionProblem(Eigen::Vector3d(0.4, 0.2, 0.5));
    p.AddHardGoal(std::make_shared<PositionGoal>(*sk, sk->GetFrame("panda_link4"),
                                                 Eigen::Vector3d(0.1, 0.0, 0.6)),
                  1e-6);
    const SolveResult res = MakeSolver("ceres-dogleg")->Solve(p, SolverOptions());
    EXPECT_EQ(res.status, SolveStatus::kInvalidInput);
    EXPECT_NE(res.message.find("hard goals"), std::string::npos) << res.message;
    EXPECT_NE(res.message.find("ceres-dogleg"), std::string::npos) << res.message;
  }
}

// Two goals on one tip, one of them an outlier far away. Plain least squares settles halfway;
// the Huber loss bounds the outlier's pull, so the tip ends much closer to the other goal.
TEST(CeresSolver, HuberLossLimitsThePullOfAConflictingGoal) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  auto sk = Panda();
  const Eigen::Vector3d inlier(0.4, 0.2, 0.5), outlier(0.4, 0.2, -3.0);
  Problem p = PandaPositionProblem(inlier);
  p.AddGoal(std::make_shared<PositionGoal>(*sk, sk->GetFrame("panda_link8"), outlier), 0.05);
  SolverOptions opt;
  opt.max_restarts = 0;
  opt.stall_steps = 0;
  opt.max_iterations = 500;
  const SolveResult plain = MakeSolver("ceres")->Solve(p, opt);
  opt.huber_loss = 0.01;
  const SolveResult huber = MakeSolver("ceres")->Solve(p, opt);
  EXPECT_EQ(plain.status, SolveStatus::kBestEffort) << plain.message;
  EXPECT_EQ(huber.status, SolveStatus::kBestEffort) << huber.message;
  const double d_plain = plain.terms[0].error.position, d_huber = huber.terms[0].error.position;
  EXPECT_GT(d_plain, 0.05);
  EXPECT_LT(d_huber, 0.2 * d_plain) << d_huber << " vs " << d_plain;
  // The plain answer is the least-squares optimum, so its plain cost is the lower one.
  EXPECT_LT(plain.cost, huber.cost);
}

TEST(CeresSolver, DoglegAndDoglegOptionSolvePoseTargets) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  auto sk = Panda();
  const FrameId tip = sk->GetFrame("panda_link8");
  Kinematics kin(*sk);
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    Problem p(sk);
    p.bounds().Lock(*sk, "panda_finger_joint1", 0.02);
    kin.Update(p.bounds().Project(testing::RandomConfiguration(*sk, rng)));
    p.AddGoal(std::make_shared<PoseGoal>(*sk, tip, kin.FramePose(tip)));
    const SolveResult a = MakeSolver("ceres-dogleg")->Solve(p, SolverOptions());
    SolverOptions opt;
    opt.dogleg = true;
    const SolveResult b = MakeSolver("ceres")->Solve(p, opt);
    EXPECT_TRUE(a.converged()) << a.message;
    EXPECT_TRUE(b.converged()) << b.message;
    // Same algorithm, same problem, same restart seed: the same answer.
    EXPECT_EQ(a.q, b.q);
  }
}

TEST(CeresSolver, IterationAndEvaluationBudgetsAreHonoured) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  Problem p = PandaPositionProblem(Eigen::Vector3d(0.4, 0.2, 0.5));
  SolverOptions opt;
  opt.max_iterations = 0;
  opt.max_restarts = 0;
  SolveResult res = MakeSolver("ceres")->Solve(p, opt);
  EXPECT_EQ(res.status, SolveStatus::kIterationLimit) << res.message;
  EXPECT_EQ(res.q, p.seed());

  opt = SolverOptions();
  opt.max_evaluations = 4;
  res = MakeSolver("ceres")->Solve(p, opt);
  EXPECT_EQ(res.status, SolveStatus::kIterationLimit) << res.message;
  EXPECT_LE(res.evaluations, 5);  // at most the evaluation of the iteration in progress more
  EXPECT_TRUE(WithinBounds(p, res.q));
}

TEST(CeresSolver, StartPointThatMeetsTheGoalsReturnsAtOnce) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  auto sk = Panda();
  Problem p(sk);
  Kinematics kin(*sk);
  kin.Update(p.seed());
  p.AddGoal(std::make_shared<PoseGoal>(*sk, sk->GetFrame("panda_link8"),
                                       kin.FramePose(sk->GetFrame("panda_link8"))));
  const SolveResult res = MakeSolver("ceres")->Solve(p, SolverOptions());
  ASSERT_TRUE(res.converged()) << res.message;
  EXPECT_EQ(res.q, p.seed());
  EXPECT_EQ(res.iterations, 0);
  EXPECT_EQ(res.restarts, 0);
}

// One attempt (no restarts, no stall test) from the straight, singular start of the Y tree
// (12 DOF, 2 leaves) and the double-Y tree (28 DOF, 4 leaves) reaches every leaf target to
// 1e-6 m within 20 iterations, as lm does in 8–9. Before the Levenberg damping, Ceres's default
// Marquardt scaling left LM at 0.3 m after 150 iterations and dogleg needed 102.
TEST(CeresSolver, OneAttemptFromTheStraightYTreeConvergesLikeLm) {
  for (int levels : {1, 2}) {
    auto sk = bench::MakeYTree(levels, 4);
    Kinematics kin(*sk);
    std::mt19937_64 rng(7 + levels);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int trial = 0; trial < 5; ++trial) {
      Eigen::VectorXd q(sk->num_dofs());
      for (int i = 0; i < q.size(); ++i) q[i] = u(rng);
      kin.Update(q);
      Problem p(sk);
      for (int l = 0; l < (levels == 1 ? 2 : 4); ++l) {
        const FrameId f = sk->GetFrame("leaf" + std::to_string(l));
        p.AddGoal(std::make_shared<PositionGoal>(*sk, f, kin.FramePosition(f)));
      }
      SolverOptions opt;
      opt.max_restarts = 0;
      opt.max_iterations = 20;
      opt.stall_steps = 0;
      opt.position_tolerance = 1e-6;
      for (const char* name : {"ceres", "ceres-dogleg", "lm"}) {
        SCOPED_TRACE(std::string(name) + " levels " + std::to_string(levels) + " trial " +
                     std::to_string(trial));
        const SolveResult res = MakeSolver(name)->Solve(p, opt);
        ASSERT_TRUE(res.converged()) << res.message;
        EXPECT_EQ(res.restarts, 0);
        EXPECT_LE(res.iterations, 20);
        kin.Update(res.q);
        for (int l = 0; l < (levels == 1 ? 2 : 4); ++l) {
          const FrameId f = sk->GetFrame("leaf" + std::to_string(l));
          kin.Update(q);
          const Eigen::Vector3d target = kin.FramePosition(f);
          kin.Update(res.q);
          EXPECT_LE((kin.FramePosition(f) - target).norm(), 1e-6);
        }
      }
    }
  }
}

}  // namespace
}  // namespace ikopt
