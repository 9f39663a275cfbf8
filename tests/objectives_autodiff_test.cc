// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Custom goals: the Jet adapter (objectives/autodiff_goal.h) and a hand-written subclass, both
// through the public gradient checker (objectives/gradient_check.h); and the checker itself
// catches wrong Jacobians, unwritten residuals and kinks.
#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "objectives/autodiff_goal.h"
#include "objectives/gradient_check.h"
#include "objectives/half_space_goal.h"
#include "objectives/jacobian_ops.h"
#include "objectives/position_goal.h"
#include "objectives/vector_pair_orientation_goal.h"
#include "solver/solver.h"
#include "tests/support/test_support.h"

namespace ikopt {
namespace {

// r = p_WF − t: the position goal, differentiated by Jets.
struct ReachResidual {
  Eigen::Vector3d target;
  template <class T>
  bool operator()(const Eigen::Matrix<T, 3, 1>& p, const Eigen::Matrix<T, 3, 3>& /*R*/,
                  T* r) const {
    for (int i = 0; i < 3; ++i) r[i] = p[i] - T(target[i]);
    return true;
  }
};

// r = [R e_x − g_x; R e_y − g_y]: the vector-pair orientation goal.
struct AxesResidual {
  Eigen::Matrix3d R_WG;
  template <class T>
  bool operator()(const Eigen::Matrix<T, 3, 1>& /*p*/, const Eigen::Matrix<T, 3, 3>& R,
                  T* r) const {
    for (int i = 0; i < 3; ++i) {
      r[i] = R(i, 0) - T(R_WG(i, 0));
      r[3 + i] = R(i, 1) - T(R_WG(i, 1));
    }
    return true;
  }
};

// Something nonlinear in both: a point 10 cm along the frame's z axis, its distance from a
// world point, and a product of pose entries.
struct MixedResidual {
  template <class T>
  bool operator()(const Eigen::Matrix<T, 3, 1>& p, const Eigen::Matrix<T, 3, 3>& R, T* r) const {
    const Eigen::Matrix<T, 3, 1> tip = p + R.col(2) * T(0.1);
    const Eigen::Matrix<T, 3, 1> d = tip - Eigen::Matrix<T, 3, 1>(T(0.3), T(-0.2), T(0.4));
    r[0] = sqrt(d.squaredNorm() + T(1e-3));
    r[1] = R(0, 1) * p.x() + sin(R(2, 2));
    return true;
  }
};

struct FailingResidual {
  template <class T>
  bool operator()(const Eigen::Matrix<T, 3, 1>&, const Eigen::Matrix<T, 3, 3>&, T* r) const {
    r[0] = T(0.0);
    return false;
  }
};

class CustomGoals : public ::testing::Test {
 protected:
  void SetUp() override {
    IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
    hand_ = sk_.GetFrame("panda_hand");
  }
  Skeleton sk_ = testing::LoadModelOrEmpty("panda/panda.urdf");
  Kinematics kin_{sk_};
  FrameId hand_;
};

TEST_F(CustomGoals, JetAdapterMatchesTheAnalyticGoals) {
  std::mt19937_64 rng(21);
  for (int i = 0; i < 20; ++i) {
    kin_.Update(testing::RandomConfiguration(sk_, rng));
    const Eigen::Vector3d t(0.3, 0.1, 0.6);
    const Eigen::Matrix3d R_WG =
        Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    const auto reach =
        MakeAutoDiffFrameGoal<3>(sk_, hand_, ReachResidual{t}, "reach", ResidualUnits::kPosition);
    const auto axes = MakeAutoDiffFrameGoal<6>(sk_, hand_, AxesResidual{R_WG}, "axes");
    const PositionGoal position(sk_, hand_, t);
    const VectorPairOrientationGoal pair(sk_, hand_, R_WG);
    Eigen::VectorXd ra, rb;
    Eigen::MatrixXd Ja, Jb;
    EvaluateObjective(*reach, kin_, &ra, &Ja);
    EvaluateObjective(position, kin_, &rb, &Jb);
    EXPECT_LT((ra - rb).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_LT((Ja - Jb).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_EQ(reach->ErrorOf(ra).position, ra.norm());
    EvaluateObjective(*axes, kin_, &ra, &Ja);
    EvaluateObjective(pair, kin_, &rb, &Jb);
    EXPECT_LT((ra - rb).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_LT((Ja - Jb).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_EQ(axes->type(), "axes");
    EXPECT_EQ(axes->ErrorOf(ra).other, ra.norm());
  }
}

TEST_F(CustomGoals, JetAdapterPassesTheGradientCheckOnPandaAndAtlas) {
  IKOPT_SKIP_WITHOUT_MODELS("atlas/atlas_minimal_contact.urdf");
  const Skeleton atlas = testing::LoadModel("atlas/atlas_minimal_contact.urdf", true);
  std::mt19937_64 rng(22);
  for (const Skeleton* sk : {static_cast<const Skeleton*>(&sk_), &atlas}) {
    const FrameId f = sk == &sk_ ? hand_ : sk->GetFrame("l_hand");
    const auto goal = MakeAutoDiffFrameGoal<2>(*sk, f, MixedResidual{}, "mixed");
    for (int i = 0; i < 20; ++i) {
      const GradientCheckResult c =
          CheckObjectiveJacobian(*goal, *sk, testing::RandomConfiguration(*sk, rng));
      EXPECT_TRUE(c.ok(1e-6)) << c.problem << " err " << c.max_relative_error;
      EXPECT_TRUE(c.kinked_columns.empty());
    }
  }
}

TEST_F(CustomGoals, FailingFunctorGivesNaNNotAnException) {
  const auto goal = MakeAutoDiffFrameGoal<1>(sk_, hand_, FailingResidual{});
  Eigen::VectorXd r;
  Eigen::MatrixXd J;
  EXPECT_NO_THROW(EvaluateObjective(*goal, kin_, &r, &J));
  EXPECT_TRUE(std::isnan(r[0]));
  EXPECT_NO_THROW(EvaluateObjective(*goal, kin_, &r, nullptr));
  EXPECT_TRUE(std::isnan(r[0]));
  // The solver reports it as a numerical failure (it never throws).
  Problem p(std::make_shared<Skeleton>(sk_));
  p.AddGoal(goal);
  SolverOptions opt;
  opt.max_restarts = 0;
  const SolveResult res = MakeSolver("lm")->Solve(p, opt);
  EXPECT_EQ(res.status, SolveStatus::kNumericalFailure) << res.message;
}

TEST_F(CustomGoals, AdapterValidatesItsFrame) {
  EXPECT_THROW(MakeAutoDiffFrameGoal<1>(sk_, FrameId{999}, FailingResidual{}, "mine"),
               std::invalid_argument);
  try {
    MakeAutoDiffFrameGoal<1>(sk_, FrameId{999}, FailingResidual{}, "mine");
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("mine.frame"), std::string::npos) << e.what();
  }
}

// The "small class with an analytic Jacobian" path (docs/goals.md, Custom goals).
class HeightGoal final : public Objective {
 public:
  HeightGoal(FrameId f, double h, bool wrong = false) : f_(f), h_(h), wrong_(wrong) {}
  std::string type() const override { return "height"; }
  int num_residuals() const override { return 1; }
  void Evaluate(const Kinematics& kin, Eigen::Ref<Eigen::VectorXd> r,
                Eigen::Ref<Eigen::MatrixXd>* J) const override {
    const Eigen::Vector3d p = kin.FramePosition(f_);
    r[0] = p.z() - h_;
    if (J) {
      AddProjectedPointJacobian(kin, f_, p, Eigen::Vector3d::UnitZ(), J->row(0));
      if (wrong_) (*J)(0, 1) *= 1.01;  // a 1% mistake in one column
    }
  }

 private:
  FrameId f_;
  double h_;
  bool wrong_;
};

// Forgets to write its second residual.
class LazyGoal final : public Objective {
 public:
  std::string type() const override { return "lazy"; }
  int num_residuals() const override { return 2; }
  void Evaluate(const Kinematics&, Eigen::Ref<Eigen::VectorXd> r,
                Eigen::Ref<Eigen::MatrixXd>*) const override {
    r[0] = 1.0;
  }
};

TEST_F(CustomGoals, TheCheckerAcceptsRightAndRejectsWrongJacobians) {
  std::mt19937_64 rng(23);
  for (int i = 0; i < 10; ++i) {
    const Eigen::VectorXd q = testing::RandomConfiguration(sk_, rng);
    EXPECT_TRUE(CheckObjectiveJacobian(HeightGoal(hand_, 0.3), sk_, q).ok(1e-6));
    const GradientCheckResult bad = CheckObjectiveJacobian(HeightGoal(hand_, 0.3, true), sk_, q);
    EXPECT_FALSE(bad.ok(1e-6));
    EXPECT_EQ(bad.worst_col, 1);
  }
  const GradientCheckResult lazy = CheckObjectiveJacobian(LazyGoal(), sk_, sk_.MidConfiguration());
  EXPECT_FALSE(lazy.problem.empty());
  EXPECT_FALSE(lazy.ok(1.0));
  EXPECT_THROW(CheckObjectiveJacobian(LazyGoal(), sk_, Eigen::VectorXd::Zero(2)),
               std::invalid_argument);
}

TEST_F(CustomGoals, TheCheckerReportsKinksInsteadOfFailing) {
  kin_.Update(sk_.MidConfiguration());
  const Eigen::Vector3d n = Eigen::Vector3d(0.2, 0.1, 1.0).normalized();
  // Exactly on the boundary of a half-space: one-sided quotients differ.
  const HalfSpaceGoal g(sk_, hand_, n, n.dot(kin_.FramePosition(hand_)));
  const GradientCheckResult c = CheckObjectiveJacobian(g, kin_);
  EXPECT_TRUE(c.problem.empty());
  EXPECT_FALSE(c.kinked_columns.empty());
}

}  // namespace
}  // namespace ikopt
