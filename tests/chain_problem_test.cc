// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// ChainProblem: the chain IK problem of `ikopt bench` and ikopt.ChainIK (the harness and the
// Python package both build it here; bench_harness_test and python/tests/test_chain_ik.py check
// their answers against each other).
#include "solver/chain_problem.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "io/urdf_loader.h"
#include "objectives/pose_goal.h"
#include "objectives/posture_goal.h"
#include "solver/solver.h"

namespace ikopt {
namespace {

class ChainProblemTest : public ::testing::Test {
 protected:
  std::shared_ptr<const Skeleton> sk_ = std::make_shared<const Skeleton>(LoadDefaultModel());
  FrameId base_ = sk_->GetFrame("panda_link0");
  FrameId tip_ = sk_->GetFrame("panda_link8");
};

TEST_F(ChainProblemTest, ChainDofsMidConfigurationAndBasePose) {
  const ChainProblem chain(sk_, base_, tip_);
  EXPECT_EQ(chain.num_dofs(), 7);
  for (int k = 0; k < 7; ++k)
    EXPECT_EQ(sk_->dof_name(chain.dofs()[k]), "panda_joint" + std::to_string(k + 1));
  EXPECT_EQ(chain.q_mid(), sk_->MidConfiguration());
  Kinematics kin(*sk_);
  kin.Update(sk_->MidConfiguration());
  EXPECT_TRUE(chain.X_WB().isApprox(kin.FramePose(base_), 0.0));
}

TEST_F(ChainProblemTest, ProblemLocksTheRestAndAimsTheTipPoseGoal) {
  const ChainProblem chain(sk_, base_, tip_);
  Eigen::Isometry3d X_BT = Eigen::Isometry3d::Identity();
  X_BT.translation() << 0.4, 0.1, 0.5;
  const Problem p = chain.MakeProblem(X_BT);
  ASSERT_EQ(p.terms().size(), 1u);
  EXPECT_EQ(p.terms()[0].name, "tip");
  const auto* goal = dynamic_cast<const PoseGoal*>(p.terms()[0].objective.get());
  ASSERT_NE(goal, nullptr);
  EXPECT_TRUE(goal->target().isApprox(chain.X_WB() * X_BT, 0.0));
  EXPECT_EQ(p.seed(), chain.q_mid());
  // The finger DOF (outside the chain) are locked at mid-limits, the chain's are free.
  for (int i = 0; i < sk_->num_dofs(); ++i) {
    const bool in_chain = i < 7;
    EXPECT_EQ(p.bounds().lower()[i] == p.bounds().upper()[i], !in_chain) << sk_->dof_name(i);
    if (!in_chain) {
      EXPECT_EQ(p.bounds().lower()[i], chain.q_mid()[i]);
    }
  }
  // SetTarget moves term 0 only.
  Problem q = p;
  X_BT.translation() << 0.3, -0.2, 0.6;
  chain.SetTarget(X_BT, &q);
  const auto* moved = dynamic_cast<const PoseGoal*>(q.terms()[0].objective.get());
  ASSERT_NE(moved, nullptr);
  EXPECT_TRUE(moved->target().isApprox(chain.X_WB() * X_BT, 0.0));
  EXPECT_EQ(q.seed(), p.seed());
  EXPECT_EQ(q.terms()[0].name, "tip");
}

TEST_F(ChainProblemTest, PostureWeightAddsAPostureTermOnTheChain) {
  const ChainProblem chain(sk_, base_, tip_, 0.01);
  const Problem p = chain.MakeProblem(Eigen::Isometry3d::Identity());
  ASSERT_EQ(p.terms().size(), 2u);
  EXPECT_EQ(p.terms()[1].name, "posture");
  EXPECT_NE(dynamic_cast<const PostureGoal*>(p.terms()[1].objective.get()), nullptr);
}

TEST_F(ChainProblemTest, ErrorsAreZeroAtTheFkOfTheChainValuesAndMeasureTheMiss) {
  const ChainProblem chain(sk_, base_, tip_);
  Kinematics kin(*sk_);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::VectorXd q_chain(7);
  for (int k = 0; k < 7; ++k) {
    const int i = chain.dofs()[k];
    q_chain[k] =
        sk_->lower_limits()[i] + u(rng) * (sk_->upper_limits()[i] - sk_->lower_limits()[i]);
  }
  const Eigen::Isometry3d X_BT = chain.TipPose(q_chain, &kin);
  ChainErrors e = chain.Errors(q_chain, X_BT, &kin);
  EXPECT_EQ(e.position, 0.0);
  EXPECT_LT(e.rotation, 1e-7);  // the angle of a rotation equal to I up to rounding
  Eigen::Isometry3d off = X_BT;
  off.translation().x() += 0.01;
  off.linear() = off.linear() * Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  e = chain.Errors(q_chain, off, &kin);
  EXPECT_NEAR(e.position, 0.01, 1e-12);
  EXPECT_NEAR(e.rotation, 0.1, 1e-9);
  // Full / ChainValues are inverse on the chain; the rest stays at mid-limits.
  const Eigen::VectorXd q = chain.Full(q_chain);
  EXPECT_EQ(chain.ChainValues(q), q_chain);
  for (int i = 7; i < sk_->num_dofs(); ++i) EXPECT_EQ(q[i], chain.q_mid()[i]);
}

TEST_F(ChainProblemTest, SolvesAReachableTarget) {
  const ChainProblem chain(sk_, base_, tip_);
  Kinematics kin(*sk_);
  Eigen::VectorXd q_chain = chain.ChainValues(chain.q_mid());
  q_chain.array() += 0.3;
  const Eigen::Isometry3d X_BT = chain.TipPose(q_chain, &kin);
  const SolveResult r =
      MakeSolver("default")->Solve(chain.MakeProblem(X_BT), ChainSolverOptions(1e-5, 0.0, 20, 1));
  ASSERT_TRUE(r.converged()) << r.message;
  const ChainErrors e = chain.Errors(chain.ChainValues(r.q), X_BT, &kin);
  EXPECT_LT(e.position, 1e-5);
  EXPECT_LT(e.rotation, 1e-5);
}

TEST_F(ChainProblemTest, OptionsCapOrBudget) {
  const SolverOptions capped = ChainSolverOptions(1e-4, 0.005, -1, 9);
  EXPECT_EQ(capped.position_tolerance, 1e-4);
  EXPECT_EQ(capped.rotation_tolerance, 1e-4);
  EXPECT_EQ(capped.time_limit_s, 0.005);
  EXPECT_EQ(capped.max_restarts, 1000000);
  EXPECT_EQ(capped.seed, 9u);
  const SolverOptions budget = ChainSolverOptions(1e-5, 0.005, 3, 0);
  EXPECT_EQ(budget.time_limit_s, 0.0);
  EXPECT_EQ(budget.max_restarts, 3);
  EXPECT_EQ(budget.max_iterations, kChainBudgetIterationsPerAttempt);
}

TEST_F(ChainProblemTest, BadChainThrowsNamingTheField) {
  try {
    ChainProblem(sk_, tip_, base_, 0.0, "--base/--tip");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("--base/--tip: ", 0), 0u) << e.what();
  }
  EXPECT_THROW(ChainProblem(sk_, base_, base_), std::invalid_argument);  // no DOF between
}

}  // namespace
}  // namespace ikopt
