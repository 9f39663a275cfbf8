// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// The two orientation forms: the log form (objectives/orientation_goal.h) and Zhao–Badler's
// vector pair (objectives/vector_pair_orientation_goal.h) are zero at the same goal, report the
// same rotation error, lead a solver to the same orientation, and the log form's Jacobian is
// exact (not the small-angle approximation) up to 3 rad of error.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

#include "objectives/gradient_check.h"
#include "objectives/orientation_goal.h"
#include "objectives/so3.h"
#include "objectives/vector_pair_orientation_goal.h"
#include "solver/solver.h"
#include "tests/support/test_support.h"

namespace ikopt {
namespace {

Eigen::VectorXd Eval(const Objective& g, const Kinematics& kin) {
  Eigen::VectorXd r;
  EvaluateObjective(g, kin, &r, nullptr);
  return r;
}

Eigen::Matrix3d RandomRotation(std::mt19937_64& rng) {
  std::normal_distribution<double> gauss;
  return Eigen::Quaterniond(gauss(rng), gauss(rng), gauss(rng), gauss(rng))
      .normalized()
      .toRotationMatrix();
}

class OrientationForms : public ::testing::Test {
 protected:
  void SetUp() override {
    IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
    tip_ = sk_.GetFrame("panda_link8");
  }
  Skeleton sk_ = testing::LoadModelOrEmpty("panda/panda.urdf");
  Kinematics kin_{sk_};
  FrameId tip_;
};

TEST_F(OrientationForms, BothAreZeroAtTheSameGoalAndAgreeOnTheError) {
  std::mt19937_64 rng(5);
  for (int i = 0; i < 50; ++i) {
    kin_.Update(testing::RandomConfiguration(sk_, rng));
    const Eigen::Matrix3d R_WF = kin_.FrameRotation(tip_);
    const OrientationGoal log_form(sk_, tip_, R_WF);
    const VectorPairOrientationGoal pair_form(sk_, tip_, R_WF);
    EXPECT_LT(Eval(log_form, kin_).norm(), 1e-12);
    EXPECT_LT(Eval(pair_form, kin_).norm(), 1e-12);

    const Eigen::Matrix3d R_WG = RandomRotation(rng);
    const OrientationGoal a(sk_, tip_, R_WG);
    const VectorPairOrientationGoal b(sk_, tip_, R_WG);
    const double angle = Eigen::AngleAxisd(R_WG.transpose() * R_WF).angle();
    EXPECT_NEAR(a.ErrorOf(Eval(a, kin_)).rotation, angle, 1e-9);
    EXPECT_NEAR(b.ErrorOf(Eval(b, kin_)).rotation, angle, 1e-7);
    EXPECT_GT(Eval(b, kin_).norm(), 0.0);
  }
}

TEST_F(OrientationForms, ASolverReachesTheSameOrientationWithEither) {
  const std::shared_ptr<const Skeleton> sk = std::make_shared<Skeleton>(sk_);
  std::mt19937_64 rng(9);
  int both = 0;
  for (int i = 0; i < 10; ++i) {
    kin_.Update(testing::RandomConfiguration(sk_, rng));
    const Eigen::Matrix3d R_WG = kin_.FrameRotation(tip_);  // reachable
    for (int form = 0; form < 2; ++form) {
      Problem p(sk);
      if (form == 0) {
        p.AddGoal(std::make_shared<OrientationGoal>(*sk, tip_, R_WG));
      } else {
        p.AddGoal(std::make_shared<VectorPairOrientationGoal>(*sk, tip_, R_WG));
      }
      SolverOptions opt;
      opt.max_restarts = 20;
      opt.other_tolerance = 1e-9;
      auto solver = MakeSolver("default");
      ASSERT_TRUE(solver);
      const SolveResult res = solver->Solve(p, opt);
      ASSERT_TRUE(res.converged()) << res.message;
      Kinematics k(*sk);
      k.Update(res.q);
      // Whichever form drove the solve, the other form is (near) zero too.
      const double err = Eigen::AngleAxisd(R_WG.transpose() * k.FrameRotation(tip_)).angle();
      EXPECT_LT(err, 1e-5);
      EXPECT_LT(Eval(OrientationGoal(*sk, tip_, R_WG), k).norm(), 1e-5);
      EXPECT_LT(Eval(VectorPairOrientationGoal(*sk, tip_, R_WG), k).norm(), 1e-5);
      ++both;
    }
  }
  EXPECT_EQ(both, 20);
}

TEST_F(OrientationForms, LogFormJacobianIsExactUpToThreeRadians) {
  std::mt19937_64 rng(13);
  std::normal_distribution<double> gauss;
  for (double angle : {0.0, 1e-5, 0.1, 0.5, 1.0, 1.5, 2.0, 2.5, 2.8, 2.95, 3.0}) {
    for (int i = 0; i < 5; ++i) {
      const Eigen::VectorXd q = testing::RandomConfiguration(sk_, rng);
      kin_.Update(q);
      const Eigen::Vector3d axis = Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng)).normalized();
      // R_WGᵀ R_WF = exp(angle · axis): the error has exactly this angle.
      const Eigen::Matrix3d R_WG =
          kin_.FrameRotation(tip_) * Eigen::AngleAxisd(-angle, axis).toRotationMatrix();
      const OrientationGoal g(sk_, tip_, R_WG);
      EXPECT_NEAR(Eval(g, kin_).norm(), angle, 1e-9);
      const GradientCheckResult c = CheckObjectiveJacobian(g, kin_);
      EXPECT_TRUE(c.problem.empty()) << c.problem;
      EXPECT_TRUE(c.kinked_columns.empty()) << "angle " << angle;
      EXPECT_LE(c.max_relative_error, 1e-6) << "angle " << angle;
      // The small-angle approximation J ≈ R_WFᵀ J_ω would be off by far more at large angles.
      if (angle >= 1.0) {
        Eigen::MatrixXd Jw;
        kin_.AngularJacobian(tip_, &Jw);
        const Eigen::MatrixXd approx = kin_.FrameRotation(tip_).transpose() * Jw;
        EXPECT_GT(testing::RelativeError(approx, c.numeric), 1e-2);
      }
    }
  }
}

TEST_F(OrientationForms, VectorPairJacobianIsExactAtAnyError) {
  std::mt19937_64 rng(17);
  for (int i = 0; i < 30; ++i) {
    kin_.Update(testing::RandomConfiguration(sk_, rng));
    const VectorPairOrientationGoal g(sk_, tip_, RandomRotation(rng));
    EXPECT_LE(CheckObjectiveJacobian(g, kin_).max_relative_error, 1e-6);
  }
}

}  // namespace
}  // namespace ikopt
