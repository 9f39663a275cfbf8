// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// The restart driver with each main backend (lm, ceres, nlopt) on the same problems: random
// reachable pose targets on real arms, both elbow branches of a planar arm against the closed
// form, locked and continuous joints, unreachable targets, bad seeds, unsupported requests.
#include "solver/solver.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>

#include "objectives/pose_goal.h"
#include "objectives/position_goal.h"
#include "solver/backends.h"
#include "tests/support/test_support.h"

namespace ikopt {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Planar two-link arm in the x-y plane: j1 at the origin, link lengths kL1, kL2, tip frame
// "tip". j1 is continuous if `continuous_base`, else revolute in (−π, π); j2 revolute (−π, π).
constexpr double kL1 = 1.0, kL2 = 0.7;
std::shared_ptr<const Skeleton> PlanarArm(bool continuous_base = false) {
  SkeletonBuilder b("planar");
  b.AddLink("base").AddLink("l1").AddLink("l2");
  JointSpec j1;
  j1.name = "j1";
  j1.type = continuous_base ? JointType::kContinuous : JointType::kRevolute;
  j1.parent_link = "base";
  j1.child_link = "l1";
  j1.lower = -M_PI;
  j1.upper = M_PI;
  JointSpec j2 = j1;
  j2.name = "j2";
  j2.type = JointType::kRevolute;
  j2.parent_link = "l1";
  j2.child_link = "l2";
  j2.X_PJ.translation() = Eigen::Vector3d(kL1, 0, 0);
  b.AddJoint(j1).AddJoint(j2);
  Eigen::Isometry3d X_LT = Eigen::Isometry3d::Identity();
  X_LT.translation() = Eigen::Vector3d(kL2, 0, 0);
  b.AddFrame("tip", "l2", X_LT);
  return std::make_shared<const Skeleton>(b.Build());
}

Eigen::Vector3d PlanarTip(double t1, double t2) {
  return {kL1 * std::cos(t1) + kL2 * std::cos(t1 + t2),
          kL1 * std::sin(t1) + kL2 * std::sin(t1 + t2), 0.0};
}

struct ChainCase {
  std::string name, file, base, tip;
};

std::vector<ChainCase> Arms() {
  return {{"panda", "panda/panda.urdf", "panda_link0", "panda_link8"},
          {"ur5e", "ur5e/ur5e.urdf", "base_link", "tool0"},
          {"iiwa14", "iiwa14/iiwa14_no_collision.urdf", "base", "iiwa_link_ee"}};
}

// Locks every DOF that does not move `tip` relative to `base` at its seed value.
void LockOffChain(Problem* p, FrameId base, FrameId tip) {
  const Skeleton& sk = p->skeleton();
  const std::vector<int> chain = sk.DofsBetween(base, tip);
  for (int i = 0; i < sk.num_dofs(); ++i) {
    if (std::find(chain.begin(), chain.end(), i) == chain.end()) {
      p->bounds().Lock(sk, sk.dof_name(i), p->seed()[i]);
    }
  }
}

bool WithinLimits(const Skeleton& sk, const Eigen::VectorXd& q) {
  for (int i = 0; i < sk.num_dofs(); ++i) {
    if (!(q[i] >= sk.lower_limits()[i] && q[i] <= sk.upper_limits()[i])) return false;
  }
  return true;
}

class BackendTest : public ::testing::TestWithParam<std::string> {
 protected:
  std::unique_ptr<Solver> MakeBackend() const {
    auto s = MakeSolver(GetParam());
    EXPECT_NE(s, nullptr) << GetParam();
    return s;
  }
};

INSTANTIATE_TEST_SUITE_P(Backends, BackendTest, ::testing::Values("lm", "ceres", "nlopt"),
                         [](const auto& info) { return info.param; });

// TRAC-IK-style protocol: 200 random configurations within limits → FK → solve from the
// mid-limit seed with restarts. Success is checked here with an independent FK, and every
// returned θ is checked against the model's limits exactly.
TEST_P(BackendTest, ReachesRandomPoseTargetsOnRealArms) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf", "ur5e/ur5e.urdf",
                            "iiwa14/iiwa14_no_collision.urdf");
  auto solver = MakeBackend();
  SolverOptions opt;  // 1e-5 m, 1e-5 rad, 100 iterations, up to 100 restarts
  for (const ChainCase& c : Arms()) {
    SCOPED_TRACE(c.name);
    auto sk = std::make_shared<const Skeleton>(testing::LoadModel(c.file));
    Kinematics kin(*sk);
    const FrameId base = sk->GetFrame(c.base), tip = sk->GetFrame(c.tip);
    std::mt19937_64 rng(2024);
    int solved = 0, violations = 0, restarts = 0;
    double worst_p = 0, worst_r = 0;
    const auto t0 = std::chrono::steady_clock::now();
    constexpr int kTrials = 200;
    for (int trial = 0; trial < kTrials; ++trial) {
      Problem p(sk);
      LockOffChain(&p, base, tip);
      // Within the limits; off-chain DOF at their locked value.
      const Eigen::VectorXd q_true = p.bounds().Project(testing::RandomConfiguration(*sk, rng));
      kin.Update(q_true);
      const Eigen::Isometry3d X_WT = kin.FramePose(tip);
      p.AddGoal(std::make_shared<PoseGoal>(*sk, tip, X_WT));
      const SolveResult res = solver->Solve(p, opt);
      violations += !WithinLimits(*sk, res.q);
      kin.Update(res.q);
      const Eigen::Isometry3d X_WE = kin.FramePose(tip);
      const double ep = (X_WE.translation() - X_WT.translation()).norm();
      const double er = Eigen::AngleAxisd(X_WT.linear().transpose() * X_WE.linear()).angle();
      if (res.converged() && ep < 1e-5 && er < 1e-5) {
        ++solved;
        worst_p = std::max(worst_p, ep);
        worst_r = std::max(worst_r, er);
      }
      restarts += res.restarts;
    }
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::cout << "[ " << GetParam() << " / " << c.name << " ] solved " << solved << "/" << kTrials
              << ", restarts " << restarts << ", worst " << worst_p << " m " << worst_r << " rad, "
              << ms / kTrials << " ms/solve\n";
    EXPECT_GE(solved, 198);  // ≥ 99 %
    EXPECT_EQ(violations, 0);
  }
}

// Both elbow branches, in distance mode with two solutions asked for, equal the closed form.
TEST_P(BackendTest, FindsBothElbowBranchesOfPlanarArm) {
  auto solver = MakeBackend();
  auto sk = PlanarArm();
  const Eigen::Vector3d target(1.2, 0.5, 0.0);
  Problem p(sk);
  p.AddGoal(std::make_shared<PositionGoal>(*sk, sk->GetFrame("tip"), target));
  p.set_seed(Eigen::Vector2d(0.3, 0.2));
  SolverOptions opt;
  opt.mode = SolveMode::kDistance;
  opt.num_solutions = 2;
  opt.max_restarts = 20;
  opt.position_tolerance = 1e-12;
  opt.gradient_tolerance = 0.0;
  opt.step_tolerance = 0.0;
  const SolveResult res = solver->Solve(p, opt);
  ASSERT_TRUE(res.converged()) << res.message;
  ASSERT_EQ(res.solutions.size(), 2u);
  const double r2 = target.head<2>().squaredNorm();
  const double c2 = (r2 - kL1 * kL1 - kL2 * kL2) / (2 * kL1 * kL2);
  for (double sign : {1.0, -1.0}) {
    const double t2 = sign * std::acos(c2);
    const double t1 = std::atan2(target.y(), target.x()) -
                      std::atan2(kL2 * std::sin(t2), kL1 + kL2 * std::cos(t2));
    int matches = 0;
    for (const Eigen::VectorXd& q : res.solutions) {
      if (std::abs(q[0] - t1) < 1e-9 && std::abs(q[1] - t2) < 1e-9) ++matches;
    }
    EXPECT_EQ(matches, 1) << "branch θ2 = " << t2 << ", θ1 = " << t1 << "; got "
                          << res.solutions[0].transpose() << " and "
                          << res.solutions[1].transpose();
  }
  // Distance mode: the first solution is the one closer to the seed.
  EXPECT_LE((res.solutions[0] - p.seed()).norm(), (res.solutions[1] - p.seed()).norm());
}

TEST_P(BackendTest, LockedJointStaysExactlyAtItsValue) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  auto solver = MakeBackend();
  auto sk = std::make_shared<const Skeleton>(testing::LoadModel("panda/panda.urdf"));
  const FrameId tip = sk->GetFrame("panda_link8");
  std::mt19937_64 rng(7);
  Kinematics kin(*sk);
  const int j4 = sk->GetDof("panda_joint4");
  const double locked = -1.5;
  for (int trial = 0; trial < 5; ++trial) {
    Problem p(sk);
    LockOffChain(&p, sk->GetFrame("panda_link0"), tip);
    p.bounds().Lock(*sk, "panda_joint4", locked);
    Eigen::VectorXd q = p.bounds().Project(testing::RandomConfiguration(*sk, rng));
    kin.Update(q);
    p.AddGoal(std::make_shared<PoseGoal>(*sk, tip, kin.FramePose(tip)));
    const SolveResult res = solver->Solve(p, SolverOptions());
    EXPECT_TRUE(res.converged()) << res.message;
    EXPECT_EQ(res.q[j4], locked);
    for (int i = 0; i < sk->num_dofs(); ++i) {
      if (p.bounds().is_locked(i)) {
        EXPECT_EQ(res.q[i], p.bounds().lower()[i]) << sk->dof_name(i);
      }
    }
  }
}

TEST_P(BackendTest, ContinuousJointCrossesPi) {
  auto solver = MakeBackend();
  auto sk = PlanarArm(/*continuous_base=*/true);
  ASSERT_EQ(sk->lower_limits()[0], -kInf);
  Problem p(sk);
  p.AddGoal(std::make_shared<PositionGoal>(*sk, sk->GetFrame("tip"), PlanarTip(M_PI + 0.3, 0.5)));
  p.set_seed(Eigen::Vector2d(M_PI - 0.2, 0.5));
  const SolveResult res = solver->Solve(p, SolverOptions());
  ASSERT_TRUE(res.converged()) << res.message;
  EXPECT_EQ(res.restarts, 0);
  // The local solve went straight across +π instead of around the circle.
  EXPECT_NEAR(res.q[0], M_PI + 0.3, 1e-4);
  EXPECT_NEAR(res.q[1], 0.5, 1e-4);
}

// Unreachable targets: best-effort, the arm aimed at the target. With the default stall test
// (stall_steps = 3) an attempt that stops making fast progress is given up, so the returned
// pose is aimed only approximately (measured: 0.03 rad planar, 0.05 rad Panda for lm and
// ceres); with stall_steps = 0 the attempts run into the minimum: exactly stretched.
TEST_P(BackendTest, UnreachableTargetStretchesPlanarArmTowardsIt) {
  auto solver = MakeBackend();
  auto sk = PlanarArm();
  const Eigen::Vector3d target(3.0, 4.0, 0.0);
  Problem p(sk);
  p.AddGoal(std::make_shared<PositionGoal>(*sk, sk->GetFrame("tip"), target));
  for (int stall_steps : {3, 0}) {
    SCOPED_TRACE("stall_steps " + std::to_string(stall_steps));
    SolverOptions opt;
    opt.max_restarts = 3;
    opt.stall_steps = stall_steps;
    const SolveResult res = solver->Solve(p, opt);
    EXPECT_EQ(res.status, SolveStatus::kBestEffort) << res.message;
    EXPECT_GT(res.cost, 1.0);
    Kinematics kin(*sk);
    kin.Update(res.q);
    const Eigen::Vector3d p_tip = kin.FramePosition(sk->GetFrame("tip"));
    const double angle = std::acos(std::min(1.0, p_tip.normalized().dot(target.normalized())));
    if (stall_steps == 0) {
      EXPECT_LT(angle, 1e-4);
      EXPECT_NEAR(p_tip.norm(), kL1 + kL2, 1e-6);  // fully stretched
    } else {
      EXPECT_LT(angle, 0.1);
      EXPECT_NEAR(p_tip.norm(), kL1 + kL2, 1e-2);
    }
  }
}

TEST_P(BackendTest, UnreachableTargetPointsPandaAtIt) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  auto solver = MakeBackend();
  auto sk = std::make_shared<const Skeleton>(testing::LoadModel("panda/panda.urdf"));
  const FrameId tip = sk->GetFrame("panda_link8");
  Problem p(sk);
  LockOffChain(&p, sk->GetFrame("panda_link0"), tip);
  const Eigen::Vector3d target(2.0, 1.5, 1.5);
  p.AddGoal(std::make_shared<PositionGoal>(*sk, tip, target));
  for (int stall_steps : {3, 0}) {
    SCOPED_TRACE("stall_steps " + std::to_string(stall_steps));
    SolverOptions opt;
    opt.max_restarts = 5;
    opt.max_iterations = 1000;  // lm crawls: ~260 iterations per attempt without the stall test
    opt.stall_steps = stall_steps;
    const SolveResult res = solver->Solve(p, opt);
    EXPECT_EQ(res.status, SolveStatus::kBestEffort) << res.message;
    EXPECT_TRUE(WithinLimits(*sk, res.q));
    Kinematics kin(*sk);
    kin.Update(res.q);
    // The shoulder (joint 2 axis) stays at the base's z = 0.333 m whatever q is.
    const Eigen::Vector3d p_shoulder = kin.FramePosition(sk->GetFrame("panda_link2"));
    const Eigen::Vector3d p_tip = kin.FramePosition(tip);
    const Eigen::Vector3d a = (p_tip - p_shoulder).normalized(),
                          b = (target - p_shoulder).normalized();
    EXPECT_LT(std::acos(std::min(1.0, a.dot(b))), stall_steps == 0 ? 1e-4 : 0.1);
  }
}

TEST_P(BackendTest, NonFiniteSeedIsInvalidInputNamingSeed) {
  auto solver = MakeBackend();
  auto sk = PlanarArm();
  Problem p(sk);
  p.AddGoal(std::make_shared<PositionGoal>(*sk, sk->GetFrame("tip"), Eigen::Vector3d(1, 1, 0)));
  for (double bad : {std::nan(""), kInf}) {
    p.set_seed(Eigen::Vector2d(0.1, bad));
    const SolveResult res = solver->Solve(p, SolverOptions());
    EXPECT_EQ(res.status, SolveStatus::kInvalidInput);
    EXPECT_NE(res.message.find("seed"), std::string::npos) << res.message;
  }
  p.set_seed(Eigen::Vector3d(0.1, 0.2, 0.3));  // wrong size
  const SolveResult res = solver->Solve(p, SolverOptions());
  EXPECT_EQ(res.status, SolveStatus::kInvalidInput);
  EXPECT_NE(res.message.find("seed"), std::string::npos) << res.message;
}

// A goal that is not finite for θ₀ > 0.6 and wants θ₀ = 1: the way to its target crosses the
// non-finite region. (Real goals never do this; backends must survive it anyway.)
class NonFiniteRegionGoal final : public Objective {
 public:
  std::string type() const override { return "non-finite-region"; }
  int num_residuals() const override { return 1; }
  void Evaluate(const Kinematics& kin, Eigen::Ref<Eigen::VectorXd> r,
                Eigen::Ref<Eigen::MatrixXd>* J) const override {
    const double t = kin.q()[0];
    r[0] = t > 0.6 ? std::nan("") : t - 1.0;
    if (J) (*J)(0, 0) += 1.0;
  }
};

TEST_P(BackendTest, NonFiniteResidualsAreSurvived) {
  auto solver = MakeBackend();
  auto sk = PlanarArm();
  Problem p(sk);
  p.AddGoal(std::make_shared<NonFiniteRegionGoal>());
  p.set_seed(Eigen::Vector2d(0.0, 0.0));
  SolverOptions opt;
  opt.max_restarts = 5;
  const SolveResult res = solver->Solve(p, opt);
  EXPECT_FALSE(res.converged());
  EXPECT_TRUE(res.q.allFinite());
  EXPECT_LE(res.q[0], 0.6) << res.message;  // never a point where the residual is not finite
  EXPECT_TRUE(WithinLimits(*sk, res.q));
  // Starting inside the region, with no restart to escape it: a numerical failure, said so.
  p.set_seed(Eigen::Vector2d(0.9, 0.0));
  opt.max_restarts = 0;
  const SolveResult bad = solver->Solve(p, opt);
  EXPECT_EQ(bad.status, SolveStatus::kNumericalFailure) << bad.message;
  EXPECT_NE(bad.message.find("non-finite"), std::string::npos) << bad.message;
  EXPECT_EQ(bad.q, p.seed());
}

TEST(Solver, LmRejectsLinearInequalityWithClearMessage) {
  auto sk = PlanarArm();
  Problem p(sk);
  p.AddGoal(std::make_shared<PositionGoal>(*sk, sk->GetFrame("tip"), Eigen::Vector3d(1, 1, 0)));
  p.linear_constraints().Add(*sk, "sum", {"j1", "j2"}, {1.0, 1.0},
                             LinearConstraint::Sense::kLessEqual, 0.5);
  const SolveResult res = MakeSolver("lm")->Solve(p, SolverOptions());
  EXPECT_EQ(res.status, SolveStatus::kInvalidInput);
  EXPECT_NE(res.message.find("lm"), std::string::npos) << res.message;
  EXPECT_NE(res.message.find("nlopt"), std::string::npos) << res.message;
}

TEST(Solver, EveryRegisteredBackendIsNamedAndConstructible) {
  const std::vector<std::string> names = SolverNames();
  for (const char* n : {"default", "lm", "ceres", "ceres-dogleg", "nlopt", "nlopt-slsqp",
                        "nlopt-lbfgs", "nlopt-mma", "nlopt-ccsaq"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
    auto s = MakeSolver(n);
    ASSERT_NE(s, nullptr) << n;
    EXPECT_EQ(s->name(), n);
  }
  EXPECT_EQ(MakeSolver("no-such-solver"), nullptr);
}

}  // namespace
}  // namespace ikopt
