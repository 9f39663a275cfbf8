// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// ProblemEvaluator: the evaluation without a Jacobian, its completion (CompleteJacobian) and
// the Report() that takes the residuals an evaluation kept at the same θ (without J, or with J
// when no term's residual depends on it) give, bit for bit, what a fresh evaluator computes;
// what was kept never outlives its θ or its problem.
#include "solver/problem_evaluator.h"

#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <random>
#include <stdexcept>

#include "objectives/pose_goal.h"
#include "objectives/posture_goal.h"
#include "solver/solver.h"
#include "tests/support/test_support.h"

namespace ikopt {
namespace {

bool SameBitsMatrix(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<size_t>(a.size())) == 0;
}

// Panda with the finger slide locked (so J goes through the evaluator's scratch), a pose goal
// of weight 4 (its rows are scaled) at level 0 and, unless told not to, a posture preference at
// level 1.
class EvaluatorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
    sk_ = std::make_shared<const Skeleton>(testing::LoadModel("panda/panda.urdf"));
    tip_ = sk_->GetFrame("panda_link8");
  }
  Problem MakeProblem(const Eigen::VectorXd& q_target, bool posture = true) const {
    Problem p(sk_);
    p.bounds().Lock(*sk_, "panda_finger_joint1", p.seed()[sk_->GetDof("panda_finger_joint1")]);
    Kinematics kin(*sk_);
    kin.Update(q_target);
    p.AddGoal(std::make_shared<PoseGoal>(*sk_, tip_, kin.FramePose(tip_)), 4.0, "pose");
    if (!posture) return p;
    p.AddGoal(std::make_shared<PostureGoal>(*sk_, sk_->MidConfiguration(),
                                            Eigen::VectorXd::Ones(sk_->num_dofs())),
              1e-3, "posture");
    return p;
  }
  // Within the limits, the finger at the value MakeProblem locks it at.
  Eigen::VectorXd Random(std::mt19937_64& rng) const {
    Eigen::VectorXd q = testing::RandomConfiguration(*sk_, rng);
    const int finger = sk_->GetDof("panda_finger_joint1");
    q[finger] = sk_->MidConfiguration()[finger];
    return q;
  }
  static void ExpectSameReports(const SolveResult& a, const SolveResult& b) {
    ASSERT_EQ(a.terms.size(), b.terms.size());
    for (size_t i = 0; i < a.terms.size(); ++i) {
      EXPECT_TRUE(SameBits(a.terms[i].residual, b.terms[i].residual)) << a.terms[i].name;
      EXPECT_EQ(a.terms[i].satisfied, b.terms[i].satisfied) << a.terms[i].name;
      EXPECT_EQ(a.terms[i].cost, b.terms[i].cost) << a.terms[i].name;
    }
    EXPECT_EQ(a.cost, b.cost);
  }
  std::shared_ptr<const Skeleton> sk_;
  FrameId tip_;
  SolverOptions options_;
};

TEST_F(EvaluatorTest, CompleteJacobianIsTheEvaluationWithJacobianCountedOnce) {
  std::mt19937_64 rng(7);
  const Problem p = MakeProblem(Random(rng));
  ProblemEvaluator ev(p, options_), fresh(p, options_);
  ASSERT_TRUE(ev.error().empty()) << ev.error();
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd x = ev.Reduce(Random(rng));
    for (int levels : {1, ev.num_levels()}) {
      ev.set_active_levels(levels);
      fresh.set_active_levels(levels);
      const int before = ev.evaluations();
      Eigen::VectorXd r_plain, r, r_fresh;
      Eigen::MatrixXd J, J_fresh;
      ASSERT_TRUE(ev.Evaluate(x, &r_plain, nullptr));
      ASSERT_TRUE(ev.CompleteJacobian(x, &r, &J));
      EXPECT_EQ(ev.evaluations(), before + 1);
      ASSERT_TRUE(fresh.Evaluate(x, &r_fresh, &J_fresh));
      EXPECT_TRUE(SameBits(r, r_fresh));
      EXPECT_TRUE(SameBits(r_plain, r_fresh));  // PoseGoal, posture: r does not depend on J
      EXPECT_TRUE(SameBitsMatrix(J, J_fresh));
    }
  }
}

TEST_F(EvaluatorTest, ReportAfterAnEvaluationWithoutJacobianIsAFreshReport) {
  std::mt19937_64 rng(11);
  const Problem p = MakeProblem(Random(rng));
  ProblemEvaluator ev(p, options_);
  ev.set_active_levels(1);  // as the restart attempts: level 0's rows only
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = Random(rng);
    Eigen::VectorXd r;
    ASSERT_TRUE(ev.Evaluate(ev.Reduce(q), &r, nullptr));
    SolveResult kept, made;
    ev.Report(q, &kept);
    ProblemEvaluator fresh(p, options_);
    fresh.Report(q, &made);
    ExpectSameReports(kept, made);
    // At another θ the kept residuals are not used.
    const Eigen::VectorXd q2 = Random(rng);
    ev.Report(q2, &kept);
    fresh.Report(q2, &made);
    ExpectSameReports(kept, made);
  }
}

// An evaluation with J keeps the residuals too when every soft term's residual does not depend
// on J (the pose goal alone; its weight 4 scales the rows, which must not reach the report), and
// not when a term may differ (the posture preference): the report is a fresh one either way.
TEST_F(EvaluatorTest, ReportAfterAnEvaluationWithJacobianIsAFreshReport) {
  std::mt19937_64 rng(17);
  for (const bool posture : {false, true}) {
    SCOPED_TRACE(posture ? "pose + posture" : "pose only");
    const Problem p = MakeProblem(Random(rng), posture);
    ProblemEvaluator ev(p, options_);
    ProblemEvaluator fresh(p, options_);
    for (int trial = 0; trial < 20; ++trial) {
      ev.set_active_levels(trial % 2 == 0 ? 1 : ev.num_levels());
      const Eigen::VectorXd q = Random(rng);
      Eigen::VectorXd r;
      Eigen::MatrixXd J;
      ASSERT_TRUE(ev.Evaluate(ev.Reduce(q), &r, &J));
      SolveResult kept, made;
      ev.Report(q, &kept);
      fresh.Report(q, &made);
      ExpectSameReports(kept, made);
    }
  }
}

// The residuals kept at θ belong to the problem they were evaluated on: a Reset to a problem
// with another target (same structure, same θ, so no forward-kinematics pass runs) must report
// the new target's residuals.
TEST_F(EvaluatorTest, ResetForgetsTheKeptResiduals) {
  std::mt19937_64 rng(13);
  const Problem p1 = MakeProblem(Random(rng));
  const Problem p2 = MakeProblem(Random(rng));
  ProblemEvaluator ev(p1, options_);
  const Eigen::VectorXd q = ev.Full(ev.Reduce(Random(rng)));
  Eigen::VectorXd r;
  ASSERT_TRUE(ev.Evaluate(ev.Reduce(q), &r, nullptr));
  ev.Reset(p2, options_);
  SolveResult kept, made;
  ev.Report(q, &kept);
  ProblemEvaluator(p2, options_).Report(q, &made);
  ExpectSameReports(kept, made);
}

// A seed that already meets the goal (no posture: its refinement would move the answer): one
// evaluation, no iteration, and the report of a fresh evaluator at the answer; then a solve on the same solver whose target moved is not answered
// from what the first solve kept.
TEST_F(EvaluatorTest, SolveAtTheGoalReportsAsAFreshEvaluator) {
  std::mt19937_64 rng(17);
  auto solver = MakeSolver("default");
  SolveResult res;
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q_goal = Random(rng);
    Problem p = MakeProblem(q_goal, /*posture=*/false);
    p.set_seed(q_goal);
    solver->Solve(p, options_, &res);
    ASSERT_TRUE(res.converged()) << res.message;
    EXPECT_EQ(res.evaluations, 1);
    EXPECT_EQ(res.iterations, 0);
    EXPECT_TRUE(SameBits(res.q, q_goal));
    SolveResult made;
    ProblemEvaluator(p, options_).Report(res.q, &made);
    ExpectSameReports(res, made);
    // The same problem object with another target: a real solve from the old answer.
    p.mutable_terms()[0].objective = std::make_shared<PoseGoal>(
        *sk_, tip_, [&] {
          Kinematics kin(*sk_);
          kin.Update(Random(rng));
          return kin.FramePose(tip_);
        }());
    solver->Solve(p, options_, &res);
    EXPECT_GT(res.evaluations, 1);
    ProblemEvaluator(p, options_).Report(res.q, &made);
    ExpectSameReports(res, made);
  }
}

// The declared one-entry form of a level (level_row_columns) is where the evaluated Jacobian has
// its non-zeros: the posture level (a locked finger: its row has no column) at every θ; the
// pose level has none; two posture terms on one DOF in a level are not of that form.
TEST_F(EvaluatorTest, LevelRowColumnsAreTheOnlyNonZerosOfTheLevelJacobian) {
  std::mt19937_64 rng(17);
  const Problem p = MakeProblem(Random(rng));
  ProblemEvaluator ev(p, options_);
  ASSERT_TRUE(ev.error().empty()) << ev.error();
  ASSERT_EQ(ev.num_levels(), 2);
  EXPECT_TRUE(ev.level_row_columns(0).empty());  // the pose goal: dense rows
  const std::vector<int>& cols = ev.level_row_columns(1);
  const int b1 = ev.level_begin(1), m1 = ev.level_begin(2) - b1;
  ASSERT_EQ(static_cast<int>(cols.size()), m1);
  int locked_rows = 0;
  for (int i = 0; i < m1; ++i) locked_rows += cols[i] < 0;
  EXPECT_EQ(locked_rows, 1) << "the locked finger's posture row";
  for (int trial = 0; trial < 10; ++trial) {
    Eigen::VectorXd r;
    Eigen::MatrixXd J;
    ASSERT_TRUE(ev.Evaluate(ev.Reduce(Random(rng)), &r, &J));
    for (int i = 0; i < m1; ++i) {
      for (int j = 0; j < J.cols(); ++j) {
        if (j == cols[i]) {
          EXPECT_NE(J(b1 + i, j), 0.0) << "row " << i;
        } else {
          EXPECT_EQ(J(b1 + i, j), 0.0) << "row " << i << ", column " << j;
        }
      }
    }
  }
  Problem twice = MakeProblem(Random(rng));
  twice.AddGoal(std::make_shared<PostureGoal>(*sk_, sk_->MidConfiguration(),
                                              Eigen::VectorXd::Ones(sk_->num_dofs())),
                1e-3, "posture again");
  ProblemEvaluator ev2(twice, options_);
  ASSERT_TRUE(ev2.error().empty()) << ev2.error();
  EXPECT_TRUE(ev2.level_row_columns(ev2.num_levels() - 1).empty());
}

// The scratch behind J (some DOF locked) is left zero on the free columns by each evaluation
// and cleared only on the locked ones before the next: J at θ after evaluations at other
// points, after an evaluation without J and after one an objective cut short by throwing is,
// bit for bit, J of a fresh evaluator at θ.
class ThrowingPoseGoal final : public Objective {
 public:
  ThrowingPoseGoal(ObjectivePtr inner, const bool* fail) : inner_(std::move(inner)), fail_(fail) {}
  std::string type() const override { return "throwing-pose"; }
  int num_residuals() const override { return inner_->num_residuals(); }
  void Evaluate(const Kinematics& kin, Eigen::Ref<Eigen::VectorXd> r,
                Eigen::Ref<Eigen::MatrixXd>* J) const override {
    inner_->Evaluate(kin, r, J);
    if (*fail_) throw std::runtime_error("cut short after writing its Jacobian");
  }
  bool AppendFrames(std::vector<FrameId>* frames) const override {
    return inner_->AppendFrames(frames);
  }

 private:
  ObjectivePtr inner_;
  const bool* fail_;
};

TEST_F(EvaluatorTest, JacobianWithLockedDofsDoesNotDependOnEarlierEvaluations) {
  std::mt19937_64 rng(29);
  Problem p = MakeProblem(Random(rng));
  bool fail = false;
  Kinematics kin(*sk_);
  kin.Update(Random(rng));
  p.AddGoal(std::make_shared<ThrowingPoseGoal>(
                std::make_shared<PoseGoal>(*sk_, sk_->GetFrame("panda_link6"),
                                           kin.FramePose(sk_->GetFrame("panda_link6"))),
                &fail),
            2.0, "second pose");
  ProblemEvaluator used(p, options_);
  ASSERT_TRUE(used.error().empty()) << used.error();
  // r and J of `used` at x, bit for bit those of a fresh evaluator of `problem`.
  auto expect_fresh = [&](const Problem& problem, const Eigen::VectorXd& x,
                          const std::string& what) {
    Eigen::VectorXd r, r_fresh;
    Eigen::MatrixXd J, J_fresh;
    ASSERT_TRUE(used.Evaluate(x, &r, &J)) << what;
    ProblemEvaluator fresh(problem, options_);
    ASSERT_TRUE(fresh.Evaluate(x, &r_fresh, &J_fresh)) << what;
    EXPECT_TRUE(SameBits(r, r_fresh)) << what;
    EXPECT_TRUE(SameBitsMatrix(J, J_fresh)) << what;
    EXPECT_NE(J.cwiseAbs().maxCoeff(), 0.0) << what;
  };
  for (int trial = 0; trial < 8; ++trial) {
    Eigen::VectorXd r;
    Eigen::MatrixXd J;
    ASSERT_TRUE(used.Evaluate(used.Reduce(Random(rng)), &r, &J));
    if (trial % 2 == 1) {
      ASSERT_TRUE(used.Evaluate(used.Reduce(Random(rng)), &r, nullptr));
    }
    if (trial % 3 == 2) {
      fail = true;
      EXPECT_THROW(used.Evaluate(used.Reduce(Random(rng)), &r, &J), std::runtime_error);
      fail = false;
    }
    expect_fresh(p, used.Reduce(Random(rng)), "trial " + std::to_string(trial));
  }
  // Reset to a problem of the same shape that locks another DOF (a column the scratch held
  // locked becomes free) and weights a posture row on a locked DOF: still a fresh J.
  Problem other(sk_);
  other.bounds().Lock(*sk_, "panda_joint7", 0.3);
  kin.Update(Random(rng));
  other.AddGoal(std::make_shared<PoseGoal>(*sk_, tip_, kin.FramePose(tip_)), 4.0, "pose");
  other.AddGoal(std::make_shared<PostureGoal>(*sk_, sk_->MidConfiguration(),
                                              Eigen::VectorXd::Ones(sk_->num_dofs())),
                1e-3, "posture");
  other.AddGoal(std::make_shared<PoseGoal>(*sk_, sk_->GetFrame("panda_link6"),
                                           kin.FramePose(sk_->GetFrame("panda_link6"))),
                2.0, "second pose");
  ASSERT_TRUE(used.CanReset(other));
  used.Reset(other, options_);
  ASSERT_TRUE(used.error().empty()) << used.error();
  for (int trial = 0; trial < 3; ++trial) {
    Eigen::VectorXd q = Random(rng);
    q[sk_->GetDof("panda_joint7")] = 0.3;
    expect_fresh(other, used.Reduce(q), "after the reset, trial " + std::to_string(trial));
  }
  // And back: the column of panda_joint7, written while locked, is free again.
  used.Reset(p, options_);
  ASSERT_TRUE(used.error().empty()) << used.error();
  expect_fresh(p, used.Reduce(Random(rng)), "after the reset back");
}

}  // namespace
}  // namespace ikopt
