// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// ProblemEvaluator's Jacobian storage (solver/problem_evaluator.h, "Jacobian storage"): with
// locked DOF it clears and copies only what the terms wrote — whole rows for a term with any
// pattern, the one entry per row of a joint-space term (Objective::AppendRowDofs). The J and r
// it returns must equal, bit for bit, the dense reference: every term evaluated on its own into
// a zeroed m × n block (EvaluateObjective), scaled by √w, its free columns stacked in level
// order — at any point, after evaluations at other points, and after a change of the active
// levels.
#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <vector>

#include "objectives/joint_limit_avoidance_goal.h"
#include "objectives/position_goal.h"
#include "objectives/posture_goal.h"
#include "objectives/smoothness_goal.h"
#include "skeleton/kinematics.h"
#include "solver/problem.h"
#include "solver/problem_evaluator.h"
#include "tests/support/test_support.h"

namespace ikopt {
namespace {

// The dense reference over the active levels (terms in the evaluator's row order: level by
// level, each in problem order; here level 0 = the position goal, level 1 = the preferences).
void Reference(const Problem& problem, const ProblemEvaluator& ev, const Eigen::VectorXd& x,
               Eigen::VectorXd* r, Eigen::MatrixXd* J) {
  const Skeleton& sk = problem.skeleton();
  Kinematics kin(sk);
  kin.Update(ev.Full(x));
  const std::vector<int>& free = ev.free_dofs();
  r->resize(ev.num_residuals());
  J->setZero(ev.num_residuals(), static_cast<Eigen::Index>(free.size()));
  int row = 0;
  for (int level = 0; level < ev.active_levels(); ++level) {
    for (size_t i = 0; i < problem.terms().size(); ++i) {
      const Term& t = problem.terms()[i];
      if (t.hard || ev.term_level(static_cast<int>(i)) != level) continue;
      Eigen::VectorXd rt;
      Eigen::MatrixXd Jt;
      EvaluateObjective(*t.objective, kin, &rt, &Jt);
      const double s = std::sqrt(t.weight);
      if (s != 1.0) {
        rt *= s;
        Jt *= s;
      }
      r->segment(row, rt.size()) = rt;
      for (size_t k = 0; k < free.size(); ++k) {
        J->col(static_cast<Eigen::Index>(k)).segment(row, rt.size()) = Jt.col(free[k]);
      }
      row += static_cast<int>(rt.size());
    }
  }
  ASSERT_EQ(row, ev.num_residuals());
}

// Bit for bit (0 == 0 whatever the sign of a zero, as the solvers read it).
void ExpectSame(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const char* what) {
  ASSERT_EQ(a.rows(), b.rows()) << what;
  ASSERT_EQ(a.cols(), b.cols()) << what;
  for (Eigen::Index j = 0; j < a.cols(); ++j) {
    for (Eigen::Index i = 0; i < a.rows(); ++i) {
      ASSERT_EQ(a(i, j), b(i, j)) << what << " (" << i << ", " << j << ")";
    }
  }
}

TEST(EvaluatorSparsity, JointSpaceTermsDeclareOneEntryPerRow) {
  const auto sk = std::make_shared<const Skeleton>(testing::MixedJointSkeleton());
  const int n = sk->num_dofs();
  Eigen::VectorXd k = Eigen::VectorXd::Ones(n);
  k[1] = 0.0;  // no row for DOF 1
  const PostureGoal posture(*sk, sk->MidConfiguration(), k);
  std::vector<int> dofs;
  EXPECT_TRUE(posture.AppendRowDofs(&dofs));
  EXPECT_EQ(dofs, posture.dofs());
  const JointLimitAvoidanceGoal jla(*sk, 0.2);
  dofs.assign(1, -7);  // appends after what is there
  EXPECT_TRUE(jla.AppendRowDofs(&dofs));
  ASSERT_EQ(static_cast<int>(dofs.size()), 1 + jla.num_residuals());
  EXPECT_EQ(dofs[0], -7);
  const PositionGoal position(*sk, sk->GetFrame("tool"), Eigen::Vector3d(0.1, 0.2, 0.3));
  dofs.clear();
  EXPECT_FALSE(position.AppendRowDofs(&dofs));  // the default: any pattern
  EXPECT_TRUE(dofs.empty());
}

TEST(EvaluatorSparsity, JacobianEqualsTheDenseReferenceBitForBit) {
  const auto sk = std::make_shared<const Skeleton>(testing::MixedJointSkeleton());
  const int n = sk->num_dofs();
  ASSERT_GE(n, 6);
  std::mt19937_64 rng(17);
  Problem problem(sk);
  const Eigen::VectorXd seed = testing::RandomConfiguration(*sk, rng);
  problem.set_seed(seed);
  problem.AddGoal(std::make_shared<PositionGoal>(*sk, sk->GetFrame("tool"),
                                                 Eigen::Vector3d(0.3, -0.2, 0.5)),
                  4.0, "reach");
  Eigen::VectorXd k = Eigen::VectorXd::Constant(n, 0.5);
  k[2] = 0.0;
  problem.AddGoal(std::make_shared<PostureGoal>(*sk, sk->MidConfiguration(), k), 0.3,
                  "posture");
  problem.AddGoal(std::make_shared<SmoothnessGoal>(*sk, seed, 2.0), 1.0, "smoothness");
  problem.AddGoal(std::make_shared<JointLimitAvoidanceGoal>(*sk, 0.45, 3.0), 2.0, "limits");
  // Two locked DOF: one the position goal moves, one with a posture row.
  problem.bounds().Lock(*sk, sk->dof_name(0), seed[0]);
  problem.bounds().Lock(*sk, sk->dof_name(3), seed[3]);
  SolverOptions options;
  ProblemEvaluator ev(problem, options);
  ASSERT_TRUE(ev.error().empty()) << ev.error();
  ASSERT_EQ(ev.num_levels(), 2);
  ASSERT_EQ(ev.num_variables(), n - 2);

  Eigen::VectorXd r, r_ref;
  Eigen::MatrixXd J, J_ref;
  std::vector<Eigen::VectorXd> points;
  for (int i = 0; i < 4; ++i) points.push_back(ev.Reduce(testing::RandomConfiguration(*sk, rng)));
  points.push_back(points[0]);  // again, after the others wrote other values
  for (const Eigen::VectorXd& x : points) {
    ASSERT_TRUE(ev.Evaluate(x, &r, &J));
    Reference(problem, ev, x, &r_ref, &J_ref);
    ExpectSame(r, r_ref, "r");
    ExpectSame(J, J_ref, "J");
  }
  // Level 0 alone, then both again: the rows of level 1 are cleared before they are written.
  ev.set_active_levels(1);
  ASSERT_TRUE(ev.Evaluate(points[1], &r, &J));
  Reference(problem, ev, points[1], &r_ref, &J_ref);
  ExpectSame(J, J_ref, "J (level 0)");
  ev.set_active_levels(2);
  J.setConstant(ev.num_residuals(), ev.num_variables(), 9.0);  // the caller's J is overwritten
  ASSERT_TRUE(ev.Evaluate(points[2], &r, &J));
  Reference(problem, ev, points[2], &r_ref, &J_ref);
  ExpectSame(r, r_ref, "r (both levels)");
  ExpectSame(J, J_ref, "J (both levels)");
  // Reset to the same terms with nothing locked (J written in place) and back.
  const Eigen::VectorXd q3 = ev.Full(points[3]);
  Problem open(sk);
  open.set_seed(seed);
  for (const Term& t : problem.terms()) open.AddGoal(t.objective, t.weight, t.name);
  ev.Reset(open, options);
  ASSERT_EQ(ev.num_variables(), n);
  ASSERT_TRUE(ev.Evaluate(q3, &r, &J));
  Reference(open, ev, q3, &r_ref, &J_ref);
  ExpectSame(J, J_ref, "J (nothing locked)");
  ev.Reset(problem, options);
  ASSERT_TRUE(ev.Evaluate(points[3], &r, &J));
  Reference(problem, ev, points[3], &r_ref, &J_ref);
  ExpectSame(J, J_ref, "J (after a reset)");
}

}  // namespace
}  // namespace ikopt
