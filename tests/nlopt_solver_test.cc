// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// NloptSolver specifics: linear equalities and inequalities held to 1e-9 where the
// unconstrained answer violates them, hard goals, what each algorithm refuses, every algorithm
// reaching a target, the "default" routing of constrained problems, budgets.
#include "solver/nlopt_solver.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "objectives/pose_goal.h"
#include "objectives/position_goal.h"
#include "solver/solver.h"
#include "tests/support/test_support.h"

namespace ikopt {
namespace {

std::shared_ptr<const Skeleton> Panda() {
  static const auto sk = std::make_shared<const Skeleton>(testing::LoadModel("panda/panda.urdf"));
  return sk;
}

const Eigen::Vector3d kTarget(0.4, 0.2, 0.5);

// Fingers locked, a position goal for panda_link8.
Problem PandaPositionProblem(const Eigen::Vector3d& p_WT = kTarget) {
  auto sk = Panda();
  Problem p(sk);
  p.bounds().Lock(*sk, "panda_finger_joint1", 0.02);
  p.AddGoal(std::make_shared<PositionGoal>(*sk, sk->GetFrame("panda_link8"), p_WT));
  return p;
}

double TipError(const Eigen::VectorXd& q, const Eigen::Vector3d& target = kTarget) {
  Kinematics kin(*Panda());
  kin.Update(q);
  return (kin.FramePosition(Panda()->GetFrame("panda_link8")) - target).norm();
}

TEST(NloptSolver, LinearEqualityViolatedByUnconstrainedAnswerIsHeld) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  auto sk = Panda();
  Problem p = PandaPositionProblem();
  const SolveResult free_res = MakeSolver("lm")->Solve(p, SolverOptions());
  ASSERT_TRUE(free_res.converged()) << free_res.message;
  const int j2 = sk->GetDof("panda_joint2"), j4 = sk->GetDof("panda_joint4");
  const double rhs = free_res.q[j2] + free_res.q[j4] + 0.4;  // violated by 0.4 rad
  p.linear_constraints().Add(*sk, "sum24", {"panda_joint2", "panda_joint4"}, {1.0, 1.0},
                             LinearConstraint::Sense::kEqual, rhs);
  for (const char* name : {"nlopt", "nlopt-slsqp", "default"}) {
    SCOPED_TRACE(name);
    const SolveResult res = MakeSolver(name)->Solve(p, SolverOptions());
    ASSERT_TRUE(res.converged()) << res.message;
    EXPECT_LE(std::abs(res.q[j2] + res.q[j4] - rhs), 1e-9);
    EXPECT_LE(res.max_constraint_violation, 1e-9);
    EXPECT_EQ(p.bounds().Violation(res.q), 0.0);
    EXPECT_LT(TipError(res.q), 1e-5);
  }
}

TEST(NloptSolver, LinearInequalityViolatedByUnconstrainedAnswerIsHeld) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  auto sk = Panda();
  Problem p = PandaPositionProblem();
  const SolveResult free_res = MakeSolver("lm")->Solve(p, SolverOptions());
  ASSERT_TRUE(free_res.converged()) << free_res.message;
  const int j1 = sk->GetDof("panda_joint1"), j3 = sk->GetDof("panda_joint3");
  // θ1 − θ3 ≤ (unconstrained value) − 0.3.
  const double rhs = free_res.q[j1] - free_res.q[j3] - 0.3;
  p.linear_constraints().Add(*sk, "le13", {"panda_joint1", "panda_joint3"}, {1.0, -1.0},
                             LinearConstraint::Sense::kLessEqual, rhs);
  for (const char* name : {"nlopt", "nlopt-mma", "nlopt-ccsaq"}) {
    SCOPED_TRACE(name);
    SolverOptions opt;
    opt.max_iterations = 1000;  // MMA / CCSAQ creep to 1e-5 m
    const SolveResult res = MakeSolver(name)->Solve(p, opt);
    ASSERT_TRUE(res.converged()) << res.message;
    EXPECT_LE(res.q[j1] - res.q[j3], rhs + 1e-9);
    EXPECT_LT(TipError(res.q), 1e-5);
  }
}

TEST(NloptSolver, HardGoalIsHeldWhileASoftGoalConflicts) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  auto sk = Panda();
  Problem p(sk);
  p.bounds().Lock(*sk, "panda_finger_joint1", 0.02);
  const FrameId tip = sk->GetFrame("panda_link8"), elbow = sk->GetFrame("panda_link4");
  p.AddHardGoal(std::make_shared<PositionGoal>(*sk, tip, kTarget), 1e-6, "tip");
  // The elbow cannot be there while the tip is at kTarget: only a compromise is possible.
  p.AddGoal(std::make_shared<PositionGoal>(*sk, elbow, Eigen::Vector3d(-0.5, -0.5, 0.1)), 1.0,
            "elbow");
  SolverOptions opt;
  opt.max_restarts = 3;
  opt.max_iterations = 500;
  const SolveResult res = MakeSolver("nlopt")->Solve(p, opt);
  EXPECT_EQ(res.status, SolveStatus::kBestEffort) << res.message;
  ASSERT_EQ(res.terms.size(), 2u);
  EXPECT_TRUE(res.terms[0].hard);
  EXPECT_LE(res.terms[0].residual.cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_TRUE(res.terms[0].satisfied);
  EXPECT_FALSE(res.terms[1].satisfied);
  EXPECT_EQ(p.bounds().Violation(res.q), 0.0);
}

TEST(NloptSolver, CompatibleHardAndSoftGoalsConverge) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  auto sk = Panda();
  Problem p(sk);
  p.bounds().Lock(*sk, "panda_finger_joint1", 0.02);
  Kinematics kin(*sk);
  std::mt19937_64 rng(3);
  kin.Update(p.bounds().Project(testing::RandomConfiguration(*sk, rng)));
  const FrameId tip = sk->GetFrame("panda_link8"), elbow = sk->GetFrame("panda_link4");
  p.AddHardGoal(std::make_shared<PositionGoal>(*sk, elbow, kin.FramePosition(elbow)), 1e-7);
  p.AddGoal(std::make_shared<PoseGoal>(*sk, tip, kin.FramePose(tip)));
  const SolveResult res = MakeSolver("default")->Solve(p, SolverOptions());  // routed to nlopt
  ASSERT_TRUE(res.converged()) << res.message;
  EXPECT_LE(res.terms[0].residual.cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_LE(res.terms[1].error.position, 1e-5);
  EXPECT_LE(res.terms[1].error.rotation, 1e-5);
}

TEST(NloptSolver, EachAlgorithmRefusesWhatItCannotHold) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  auto sk = Panda();
  auto expect_refused = [](const Problem& p, const char* name, const char* words) {
    SCOPED_TRACE(name);
    const SolveResult res = MakeSolver(name)->Solve(p, SolverOptions());
    EXPECT_EQ(res.status, SolveStatus::kInvalidInput);
    EXPECT_NE(res.message.find(name), std::string::npos) << res.message;
    EXPECT_NE(res.message.find(words), std::string::npos) << res.message;
  };
  Problem le = PandaPositionProblem();
  le.linear_constraints().Add(*sk, "le", {"panda_joint1"}, {1.0},
                              LinearConstraint::Sense::kLessEqual, 0.2);
  expect_refused(le, "nlopt-lbfgs", "L-BFGS takes bounds only");
  Problem eq = PandaPositionProblem();
  eq.linear_constraints().Add(*sk, "eq", {"panda_joint1", "panda_joint2"}, {1.0, 1.0},
                              LinearConstraint::Sense::kEqual, 0.2);
  expect_refused(eq, "nlopt-lbfgs", "L-BFGS takes bounds only");
  expect_refused(eq, "nlopt-mma", "linear equalities");
  expect_refused(eq, "nlopt-ccsaq", "linear equalities");
  Problem hard = PandaPositionProblem();
  hard.AddHardGoal(std::make_shared<PositionGoal>(*sk, sk->GetFrame("panda_link4"), kTarget), 1e-6);
  expect_refused(hard, "nlopt-lbfgs", "hard goals");
  expect_refused(hard, "nlopt-mma", "hard goals");
  expect_refused(hard, "nlopt-ccsaq", "hard goals");
  // A constraint decided by locked joints alone, and violated by their values.
  Problem locked = PandaPositionProblem();
  locked.bounds().Lock(*sk, "panda_joint7", 0.5);
  locked.linear_constraints().Add(*sk, "stuck", {"panda_joint7"}, {1.0},
                                  LinearConstraint::Sense::kLessEqual, 0.1);
  expect_refused(locked, "nlopt", "only locked joints");
}

TEST(NloptSolver, EveryAlgorithmReachesAPositionTarget) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  for (const char* name : {"nlopt", "nlopt-slsqp", "nlopt-lbfgs", "nlopt-mma", "nlopt-ccsaq"}) {
    SCOPED_TRACE(name);
    Problem p = PandaPositionProblem();
    SolverOptions opt;
    opt.max_iterations = 1000;
    const SolveResult res = MakeSolver(name)->Solve(p, opt);
    ASSERT_TRUE(res.converged()) << res.message;
    EXPECT_LT(TipError(res.q), 1e-5);
    EXPECT_EQ(p.bounds().Violation(res.q), 0.0);
  }
}

TEST(NloptSolver, EvaluationBudgetIsHonoured) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  Problem p = PandaPositionProblem();
  SolverOptions opt;
  opt.max_evaluations = 5;
  const SolveResult res = MakeSolver("nlopt")->Solve(p, opt);
  EXPECT_EQ(res.status, SolveStatus::kIterationLimit) << res.message;
  EXPECT_LE(res.evaluations, 5);
  opt = SolverOptions();
  opt.max_iterations = 0;
  opt.max_restarts = 2;
  const SolveResult none = MakeSolver("nlopt")->Solve(p, opt);
  EXPECT_EQ(none.status, SolveStatus::kIterationLimit) << none.message;
  EXPECT_EQ(none.evaluations, 0);
}

TEST(NloptSolver, NoFreeVariablesIsJudgedAtTheSeed) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  auto sk = Panda();
  Problem p(sk);
  for (int i = 0; i < sk->num_dofs(); ++i) p.bounds().Lock(*sk, sk->dof_name(i), p.seed()[i]);
  Kinematics kin(*sk);
  kin.Update(p.seed());
  p.AddGoal(std::make_shared<PositionGoal>(*sk, sk->GetFrame("panda_link8"),
                                           kin.FramePosition(sk->GetFrame("panda_link8"))));
  const SolveResult res = MakeSolver("nlopt")->Solve(p, SolverOptions());
  ASSERT_TRUE(res.converged()) << res.message;
  EXPECT_EQ(res.q, p.seed());
}

}  // namespace
}  // namespace ikopt
