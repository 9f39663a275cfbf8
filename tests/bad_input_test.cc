// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// The bad-input catalogue of docs/robustness.md, one test per row: what ikopt promises for each
// malformed or extreme input (an error naming the field, a projected seed with a note, an honest
// best-effort status), checked. Nothing here may crash, hang or return NaN.
//
// Also the finite-output sweep: for finite but extreme input (coincident points, zero
// distances, straight-arm singular seeds, targets at a frame's origin, half-turn errors) every
// goal type and every solver returns finite values.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <string>

#include "constraints/joint_bounds.h"
#include "constraints/linear_constraints.h"
#include "io/animation_file.h"
#include "io/bvh.h"
#include "io/bvh_limits.h"
#include "io/goal_file.h"
#include "io/urdf_loader.h"
#include "objectives/aim_goal.h"
#include "objectives/banded_goal.h"
#include "objectives/direction_goal.h"
#include "objectives/distance_goal.h"
#include "objectives/half_space_goal.h"
#include "objectives/joint_limit_avoidance_goal.h"
#include "objectives/line_goal.h"
#include "objectives/orientation_goal.h"
#include "objectives/plane_goal.h"
#include "objectives/pose_goal.h"
#include "objectives/position_goal.h"
#include "objectives/posture_goal.h"
#include "objectives/smoothness_goal.h"
#include "objectives/support_polygon_goal.h"
#include "objectives/vector_pair_orientation_goal.h"
#include "skeleton/kinematics.h"
#include "solver/problem.h"
#include "solver/solver.h"
#include "tests/support/goal_registry.h"
#include "tests/support/test_support.h"

namespace ikopt {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Runs f, expects std::invalid_argument whose message contains `field`.
void ExpectInvalidArgument(const std::function<void()>& f, const std::string& field) {
  try {
    f();
    ADD_FAILURE() << "expected std::invalid_argument naming '" << field << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos)
        << "message '" << e.what() << "' does not name '" << field << "'";
  }
}

std::shared_ptr<const Skeleton> Panda() {
  return std::make_shared<const Skeleton>(testing::LoadModel("panda/panda.urdf"));
}

// A three-joint arm (z, y, y axes) whose three joints sit at the SAME point (zero-length links)
// and whose tip frame and masses coincide with them too: every lever arm is zero.
std::shared_ptr<const Skeleton> CoincidentArm() {
  SkeletonBuilder b("coincident");
  Inertial mass;
  mass.mass = 1.0;  // all at the common point: the centre of mass is there too
  b.AddLink("base").AddLink("a", mass).AddLink("b").AddLink("c", mass);
  const Eigen::Vector3d axes[3] = {Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY(),
                                   Eigen::Vector3d::UnitY()};
  const char* links[4] = {"base", "a", "b", "c"};
  for (int i = 0; i < 3; ++i) {
    JointSpec js;
    js.name = "j" + std::to_string(i);
    js.type = JointType::kRevolute;
    js.parent_link = links[i];
    js.child_link = links[i + 1];
    js.axis = axes[i];
    js.lower = -2.0;
    js.upper = 2.0;
    b.AddJoint(js);
  }
  b.AddFrame("tip", "c", Eigen::Isometry3d::Identity());
  return std::make_shared<const Skeleton>(b.Build());
}

// Every number in a SolveResult that should be finite.
void ExpectFiniteResult(const SolveResult& r, const std::string& what) {
  EXPECT_TRUE(r.q.allFinite()) << what;
  EXPECT_TRUE(std::isfinite(r.cost)) << what;
  EXPECT_TRUE(std::isfinite(r.max_constraint_violation)) << what;
  EXPECT_TRUE(std::isfinite(r.time_s)) << what;
  for (const TermReport& t : r.terms) {
    EXPECT_TRUE(t.residual.allFinite()) << what << " term " << t.name;
    EXPECT_TRUE(std::isfinite(t.cost)) << what << " term " << t.name;
    EXPECT_TRUE(std::isfinite(t.error.position) && std::isfinite(t.error.rotation) &&
                std::isfinite(t.error.other))
        << what << " term " << t.name;
  }
  for (const Eigen::VectorXd& s : r.solutions) EXPECT_TRUE(s.allFinite()) << what;
}

SolverOptions SmallBudget() {
  SolverOptions o;
  o.max_iterations = 30;
  o.max_restarts = 2;
  return o;
}

// ---- NaN / Inf ------------------------------------------------------------------------------

TEST(BadInput, NonFiniteTargetsThrowNamingTheField) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  const auto sk = Panda();
  const FrameId hand = sk->GetFrame("panda_hand");
  for (double bad : {kNaN, kInf, -kInf}) {
    const Eigen::Vector3d p(0.3, bad, 0.5);
    ExpectInvalidArgument([&] { PositionGoal(*sk, hand, p); }, "position.target");
    ExpectInvalidArgument([&] { PositionGoal(*sk, hand, Eigen::Vector3d(0.3, 0, 0.5), p); },
                          "position.point");
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = p;
    ExpectInvalidArgument([&] { PoseGoal(*sk, hand, X); }, "pose");
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    R(0, 1) = bad;
    ExpectInvalidArgument([&] { OrientationGoal(*sk, hand, R); }, "orientation");
    ExpectInvalidArgument([&] { AimGoal(*sk, hand, Eigen::Vector3d::UnitZ(), p); }, "aim.target");
    ExpectInvalidArgument([&] { DirectionGoal(*sk, hand, Eigen::Vector3d::UnitZ(), p); },
                          "direction.direction");
    ExpectInvalidArgument([&] { PlaneGoal(*sk, hand, Eigen::Vector3d::UnitZ(), bad); },
                          "plane.offset");
    ExpectInvalidArgument([&] { LineGoal(*sk, hand, p, Eigen::Vector3d::UnitZ()); }, "line.origin");
    ExpectInvalidArgument([&] { HalfSpaceGoal(*sk, hand, p, 0.0); }, "half_space.normal");
    ExpectInvalidArgument(
        [&] { DistanceGoal(*sk, hand, p, sk->root_frame(), Eigen::Vector3d::Zero(), 0.1); },
        "distance.point");
  }
  // A NaN weight is refused by the problem.
  Problem problem(sk);
  ExpectInvalidArgument(
      [&] {
        problem.AddGoal(std::make_shared<PositionGoal>(*sk, hand, Eigen::Vector3d(0.3, 0, 0.5)),
                        kNaN, "reach");
      },
      "reach.weight");
}

TEST(BadInput, NonFiniteOrWrongSizeSeedIsInvalidInputNamingSeed) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  const auto sk = Panda();
  const FrameId hand = sk->GetFrame("panda_hand");
  for (const std::string& solver_name : SolverNames()) {
    SCOPED_TRACE(solver_name);
    auto solver = MakeSolver(solver_name);
    ASSERT_NE(solver, nullptr);
    for (int variant = 0; variant < 3; ++variant) {
      Problem problem(sk);
      problem.AddGoal(std::make_shared<PositionGoal>(*sk, hand, Eigen::Vector3d(0.3, 0.1, 0.5)));
      Eigen::VectorXd seed = sk->MidConfiguration();
      if (variant == 0) seed[2] = kNaN;
      if (variant == 1) seed[0] = -kInf;
      if (variant == 2) seed.resize(3);
      problem.set_seed(seed);
      const SolveResult r = solver->Solve(problem, SmallBudget());
      EXPECT_EQ(r.status, SolveStatus::kInvalidInput);
      EXPECT_NE(r.message.find("seed"), std::string::npos) << r.message;
    }
  }
}

TEST(BadInput, NonFiniteLimitsAreRejectedNamingTheJoint) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  const auto sk = Panda();
  JointBounds bounds(*sk);
  ExpectInvalidArgument([&] { bounds.Set(*sk, "panda_joint3", kNaN, 1.0); }, "panda_joint3");
  ExpectInvalidArgument([&] { bounds.Set(*sk, "panda_joint3", -1.0, kNaN); }, "panda_joint3");
  ExpectInvalidArgument([&] { bounds.Lock(*sk, "panda_joint3", kInf); }, "panda_joint3");
  ExpectInvalidArgument([&] { bounds.Set(*sk, "panda_joint3", kInf, kInf); }, "panda_joint3");
  // Infinite bounds are legal: they mean "unbounded".
  EXPECT_NO_THROW(bounds.Set(*sk, "panda_joint3", -kInf, kInf));

  // The builder and the URDF loader refuse NaN limits and an empty interval at infinity.
  for (const auto& [lo, hi] : {std::pair{kNaN, 1.0}, std::pair{0.0, kNaN}, std::pair{kInf, kInf},
                               std::pair{-kInf, -kInf}}) {
    SkeletonBuilder b;
    b.AddLink("a").AddLink("b");
    JointSpec js;
    js.name = "elbow";
    js.type = JointType::kRevolute;
    js.parent_link = "a";
    js.child_link = "b";
    js.lower = lo;
    js.upper = hi;
    b.AddJoint(js);
    ExpectInvalidArgument([&] { (void)b.Build(); }, "elbow");
  }
  const std::string urdf =
      "<robot name='r'><link name='a'/><link name='b'/>"
      "<joint name='elbow' type='revolute'><parent link='a'/><child link='b'/>"
      "<limit lower='nan' upper='1' effort='1' velocity='1'/></joint></robot>";
  const auto loaded = LoadUrdfString(urdf, "nan_limit.urdf");
  ASSERT_FALSE(loaded.ok());
  EXPECT_NE(loaded.error().find("nan_limit.urdf"), std::string::npos) << loaded.error();
}

TEST(BadInput, NonFiniteOriginOrAxisIsRejectedNamingTheJoint) {
  for (int variant = 0; variant < 3; ++variant) {
    SkeletonBuilder b;
    b.AddLink("a").AddLink("b");
    JointSpec js;
    js.name = "shoulder";
    js.type = JointType::kContinuous;
    js.parent_link = "a";
    js.child_link = "b";
    if (variant == 0) js.X_PJ.translation() = Eigen::Vector3d(kNaN, 0, 0);
    if (variant == 1) js.X_PJ.linear()(1, 1) = kInf;
    if (variant == 2) js.axis = Eigen::Vector3d(0, kNaN, 1);
    b.AddJoint(js);
    ExpectInvalidArgument([&] { (void)b.Build(); }, "shoulder");
  }
  for (const std::string origin : {"xyz='nan 0 0'", "rpy='0 inf 0'", "xyz='1e999 0 0'"}) {
    const std::string urdf =
        "<robot name='r'><link name='a'/><link name='b'/>"
        "<joint name='shoulder' type='continuous'><parent link='a'/>"
        "<child link='b'/><origin " +
        origin + "/></joint></robot>";
    const auto loaded = LoadUrdfString(urdf, "bad_origin.urdf");
    ASSERT_FALSE(loaded.ok()) << origin;
    EXPECT_NE(loaded.error().find("bad_origin.urdf"), std::string::npos) << loaded.error();
  }
}

// Finite but absurd magnitudes (found by the fuzz targets' finiteness check): two origins of
// 1e308 m in a chain, limits of 1e308, masses of 1e308 kg made FK, the mid configuration or
// the centre of mass overflow to ±inf. The builder refuses them naming the joint or link.
TEST(BadInput, MagnitudesThatOverflowKinematicsAreRejectedNamingTheJoint) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"<joint name='j1' type='fixed'><parent link='a'/><child link='b'/>"
       "<origin xyz='1e308 0 0'/></joint>",
       "joint 'j1': origin farther than 1e+09 m"},
      {"<joint name='j1' type='prismatic'><parent link='a'/><child link='b'/>"
       "<limit lower='1e308' upper='1.5e308' effort='1' velocity='1'/></joint>",
       "joint 'j1': lower limit 1e+308 beyond"},
      {"<joint name='j1' type='revolute'><parent link='a'/><child link='b'/>"
       "<limit lower='-1' upper='1e13' effort='1' velocity='1'/></joint>",
       "joint 'j1': upper limit 1e+13 beyond"},
  };
  for (const auto& [joint, message] : cases) {
    const std::string urdf = "<robot name='r'><link name='a'/><link name='b'/>" + joint + "</robot>";
    const auto loaded = LoadUrdfString(urdf, "huge.urdf");
    ASSERT_FALSE(loaded.ok()) << joint;
    EXPECT_NE(loaded.error().find("huge.urdf"), std::string::npos) << loaded.error();
    EXPECT_NE(loaded.error().find(message), std::string::npos) << loaded.error();
  }
  {
    SkeletonBuilder b;
    Inertial heavy;
    heavy.mass = 1e308;
    b.AddLink("a").AddLink("b", heavy);
    JointSpec js;
    js.name = "j";
    js.type = JointType::kRevolute;
    js.parent_link = "a";
    js.child_link = "b";
    b.AddJoint(js);
    ExpectInvalidArgument([&] { (void)b.Build(); }, "link 'b': inertial mass above");
  }
  {
    SkeletonBuilder b;
    b.AddLink("a").AddFrame("tip", "a", Eigen::Isometry3d(Eigen::Translation3d(0, 0, -2e9)));
    ExpectInvalidArgument([&] { (void)b.Build(); }, "tip");
  }
  // At the bounds the figure is accepted, and its mid configuration and FK are finite.
  SkeletonBuilder b;
  b.AddLink("a").AddLink("b").AddLink("c");
  for (const char* name : {"j1", "j2"}) {
    JointSpec js;
    js.name = name;
    js.type = JointType::kPrismatic;
    js.parent_link = name == std::string("j1") ? "a" : "b";
    js.child_link = name == std::string("j1") ? "b" : "c";
    js.X_PJ.translation() = Eigen::Vector3d(SkeletonBuilder::kMaxLength, 0, 0);
    js.lower = SkeletonBuilder::kMaxLimit / 2;
    js.upper = SkeletonBuilder::kMaxLimit;
    b.AddJoint(js);
  }
  const Skeleton sk = b.Build();
  const Eigen::VectorXd mid = sk.MidConfiguration();
  EXPECT_DOUBLE_EQ(mid[0], 0.75 * SkeletonBuilder::kMaxLimit);
  Kinematics kin(sk);
  kin.Update(mid);
  EXPECT_TRUE(kin.FramePosition(sk.GetFrame("c")).allFinite());
}

// ---- structure ------------------------------------------------------------------------------

TEST(BadInput, EmptySkeletonIsRejectedAndZeroDofSkeletonSolvesHonestly) {
  ExpectInvalidArgument([] { (void)SkeletonBuilder("nothing").Build(); }, "no links");
  const auto empty_urdf = LoadUrdfString("<robot name='r'/>", "empty.urdf");
  EXPECT_FALSE(empty_urdf.ok());
  EXPECT_FALSE(LoadUrdfString("", "empty.urdf").ok());

  // One link, no joint: 0 DOF. A goal it already meets converges; one it cannot meet is
  // best-effort, never an error or a crash.
  SkeletonBuilder b("rock");
  b.AddLink("rock");
  auto sk = std::make_shared<const Skeleton>(b.Build());
  ASSERT_EQ(sk->num_dofs(), 0);
  for (const std::string& solver_name : SolverNames()) {
    SCOPED_TRACE(solver_name);
    auto solver = MakeSolver(solver_name);
    Problem met(sk);
    met.AddGoal(std::make_shared<PositionGoal>(*sk, sk->root_frame(), Eigen::Vector3d::Zero()));
    const SolveResult r1 = solver->Solve(met, SmallBudget());
    EXPECT_EQ(r1.status, SolveStatus::kConverged) << r1.message;
    Problem unmet(sk);
    unmet.AddGoal(std::make_shared<PositionGoal>(*sk, sk->root_frame(), Eigen::Vector3d(1, 0, 0)));
    const SolveResult r2 = solver->Solve(unmet, SmallBudget());
    EXPECT_FALSE(r2.converged()) << r2.message;
    EXPECT_NE(r2.status, SolveStatus::kInvalidInput) << r2.message;
    ExpectFiniteResult(r2, solver_name);
    // No goal at all: nothing to do, and that is a success.
    Problem none(sk);
    const SolveResult r3 = solver->Solve(none, SmallBudget());
    EXPECT_EQ(r3.status, SolveStatus::kConverged) << r3.message;
  }
}

TEST(BadInput, GoalOnUnknownFrameThrowsNamingFieldAndName) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  const auto sk = Panda();
  ExpectInvalidArgument([&] { (void)sk->GetFrame("panda_hnd", "goals[0].frame"); },
                        "goals[0].frame");
  ExpectInvalidArgument([&] { (void)sk->GetFrame("panda_hnd", "goals[0].frame"); }, "panda_hnd");
  const FrameId bogus{sk->num_frames() + 5};
  ExpectInvalidArgument([&] { PositionGoal(*sk, bogus, Eigen::Vector3d::Zero()); },
                        "position.frame");
  ExpectInvalidArgument([&] { PoseGoal(*sk, FrameId{-1}, Eigen::Isometry3d::Identity()); },
                        "frame");
  ExpectInvalidArgument(
      [&] { AimGoal(*sk, bogus, Eigen::Vector3d::UnitZ(), Eigen::Vector3d::Zero()); }, "aim.frame");
  ExpectInvalidArgument([&] { (void)sk->GetDof("panda_joint9", "bounds"); }, "panda_joint9");
}

TEST(BadInput, ZeroLengthLinksAndCoincidentJointsGiveFiniteResults) {
  const auto sk = CoincidentArm();
  const FrameId tip = sk->GetFrame("tip");
  Kinematics kin(*sk);
  kin.Update(sk->ZeroConfiguration());
  Eigen::MatrixXd J;
  kin.FrameJacobian(tip, &J);
  EXPECT_TRUE(J.allFinite());
  // The position part is identically zero (every lever arm vanishes); the angular part is not.
  EXPECT_EQ(J.topRows(3).norm(), 0.0);
  EXPECT_GT(J.bottomRows(3).norm(), 0.0);

  // A position goal away from the point cannot move it (best-effort, finite), one at the point
  // is met; an orientation goal is reachable with zero-length links.
  for (const std::string& solver_name : SolverNames()) {
    SCOPED_TRACE(solver_name);
    auto solver = MakeSolver(solver_name);
    Problem away(sk);
    away.AddGoal(std::make_shared<PositionGoal>(*sk, tip, Eigen::Vector3d(0.5, 0, 0)));
    const SolveResult r1 = solver->Solve(away, SmallBudget());
    EXPECT_FALSE(r1.converged());
    EXPECT_NE(r1.status, SolveStatus::kInvalidInput) << r1.message;
    ExpectFiniteResult(r1, solver_name + " away");
    Problem at(sk);
    at.AddGoal(std::make_shared<PositionGoal>(*sk, tip, Eigen::Vector3d::Zero()));
    const SolveResult r2 = solver->Solve(at, SmallBudget());
    EXPECT_EQ(r2.status, SolveStatus::kConverged) << r2.message;
    ExpectFiniteResult(r2, solver_name + " at");
    Problem turn(sk);
    turn.AddGoal(std::make_shared<OrientationGoal>(
        *sk, tip, Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix()));
    const SolveResult r3 = solver->Solve(turn, SmallBudget());
    ExpectFiniteResult(r3, solver_name + " turn");
  }
}

// ---- constraints and limits -----------------------------------------------------------------

TEST(BadInput, InfeasibleLinearConstraintsAreNeverReportedConverged) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  const auto sk = Panda();
  const FrameId hand = sk->GetFrame("panda_hand");
  Kinematics kin(*sk);
  kin.Update(sk->MidConfiguration());
  const Eigen::Vector3d reachable = kin.FramePosition(hand);
  for (int variant = 0; variant < 2; ++variant) {
    Problem problem(sk);
    problem.AddGoal(std::make_shared<PositionGoal>(*sk, hand, reachable));
    if (variant == 0) {
      // Contradictory equalities: θ1 = 0.5 and θ1 = −0.5.
      problem.linear_constraints().Add(*sk, "a", {"panda_joint1"}, {1.0},
                                       LinearConstraint::Sense::kEqual, 0.5);
      problem.linear_constraints().Add(*sk, "b", {"panda_joint1"}, {1.0},
                                       LinearConstraint::Sense::kEqual, -0.5);
    } else {
      // Inconsistent with the joint limits: θ2 ≤ −10 rad while θ2 ∈ [−1.76, 1.76].
      problem.linear_constraints().Add(*sk, "c", {"panda_joint2"}, {1.0},
                                       LinearConstraint::Sense::kLessEqual, -10.0);
    }
    for (const char* solver_name : {"default", "nlopt", "nlopt-mma", "ceres", "lm"}) {
      SCOPED_TRACE(std::to_string(variant) + " " + solver_name);
      const SolveResult r = MakeSolver(solver_name)->Solve(problem, SmallBudget());
      EXPECT_FALSE(r.converged()) << r.message;
      EXPECT_FALSE(r.message.empty());
      ExpectFiniteResult(r, solver_name);
      if (r.status != SolveStatus::kInvalidInput) {
        EXPECT_GT(r.max_constraint_violation, 0.1) << r.message;
        // Whatever it returns stays within the joint limits.
        EXPECT_LE(JointBounds(*sk).Violation(r.q), 1e-12);
      }
    }
  }
}

TEST(BadInput, LowerAboveUpperIsRejectedNamingTheJoint) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  const auto sk = Panda();
  JointBounds bounds(*sk);
  ExpectInvalidArgument([&] { bounds.Set(*sk, "panda_joint4", 0.5, -0.5); }, "panda_joint4");
  SkeletonBuilder b;
  b.AddLink("a").AddLink("b");
  JointSpec js;
  js.name = "knee";
  js.type = JointType::kPrismatic;
  js.parent_link = "a";
  js.child_link = "b";
  js.lower = 0.2;
  js.upper = 0.1;
  b.AddJoint(js);
  ExpectInvalidArgument([&] { (void)b.Build(); }, "knee");
  const std::string urdf =
      "<robot name='r'><link name='a'/><link name='b'/>"
      "<joint name='knee' type='prismatic'><parent link='a'/><child link='b'/>"
      "<limit lower='0.2' upper='0.1' effort='1' velocity='1'/></joint></robot>";
  const auto loaded = LoadUrdfString(urdf, "swapped.urdf");
  ASSERT_FALSE(loaded.ok());
  EXPECT_NE(loaded.error().find("knee"), std::string::npos) << loaded.error();
  EXPECT_NE(loaded.error().find("swapped.urdf"), std::string::npos) << loaded.error();
  // Problem bounds that were edited to lower > upper behind JointBounds' back cannot exist
  // (the members are private), so Solve's own check is the last line: covered by Set above.
}

TEST(BadInput, SeedOutsideTheLimitsIsProjectedWithANote) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  const auto sk = Panda();
  const FrameId hand = sk->GetFrame("panda_hand");
  Kinematics kin(*sk);
  kin.Update(sk->MidConfiguration());
  const Eigen::Vector3d reachable = kin.FramePosition(hand) + Eigen::Vector3d(0.05, 0.02, -0.03);
  for (const std::string& solver_name : SolverNames()) {
    SCOPED_TRACE(solver_name);
    Problem problem(sk);
    problem.AddGoal(std::make_shared<PositionGoal>(*sk, hand, reachable));
    Eigen::VectorXd seed = sk->MidConfiguration();
    seed[3] = 2.0;   // panda_joint4 ∈ [−3.07, −0.07]
    seed[0] = -9.0;  // panda_joint1 ∈ [−2.90, 2.90]
    problem.set_seed(seed);
    SolverOptions options = SmallBudget();
    options.max_iterations = 200;
    options.max_restarts = 20;
    const SolveResult r = MakeSolver(solver_name)->Solve(problem, options);
    ExpectFiniteResult(r, solver_name);
    EXPECT_NE(r.status, SolveStatus::kInvalidInput) << r.message;
    EXPECT_NE(r.message.find("projected"), std::string::npos) << r.message;
    EXPECT_LE(JointBounds(*sk).Violation(r.q), 1e-12);
  }
}

TEST(BadInput, ZeroIterationAndTinyTimeBudgetsReturnHonestStatus) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  const auto sk = Panda();
  const FrameId hand = sk->GetFrame("panda_hand");
  Problem problem(sk);
  problem.AddGoal(std::make_shared<PositionGoal>(*sk, hand, Eigen::Vector3d(0.4, 0.2, 0.4)));
  for (const std::string& solver_name : SolverNames()) {
    SCOPED_TRACE(solver_name);
    auto solver = MakeSolver(solver_name);
    SolverOptions zero_iter;
    zero_iter.max_iterations = 0;
    zero_iter.max_restarts = 3;
    const SolveResult r1 = solver->Solve(problem, zero_iter);
    EXPECT_EQ(r1.status, SolveStatus::kIterationLimit) << r1.message;
    ExpectFiniteResult(r1, "zero iterations");
    EXPECT_EQ(r1.q, problem.seed());

    SolverOptions tiny_time;
    tiny_time.time_limit_s = 1e-9;  // 0 means "no limit"; this is as close to zero as it gets
    const SolveResult r2 = solver->Solve(problem, tiny_time);
    EXPECT_EQ(r2.status, SolveStatus::kTimeLimit) << r2.message;
    ExpectFiniteResult(r2, "tiny time");

    SolverOptions one_eval;
    one_eval.max_evaluations = 1;
    const SolveResult r3 = solver->Solve(problem, one_eval);
    EXPECT_EQ(r3.status, SolveStatus::kIterationLimit) << r3.message;
    ExpectFiniteResult(r3, "one evaluation");

    for (int variant = 0; variant < 4; ++variant) {
      SolverOptions bad;
      if (variant == 0) bad.max_iterations = -1;
      if (variant == 1) bad.time_limit_s = kNaN;
      if (variant == 2) bad.position_tolerance = kNaN;
      if (variant == 3) bad.num_solutions = 0;
      const SolveResult r4 = solver->Solve(problem, bad);
      EXPECT_EQ(r4.status, SolveStatus::kInvalidInput) << variant;
      EXPECT_NE(r4.message.find("options"), std::string::npos) << r4.message;
    }
  }
}

// ---- files ----------------------------------------------------------------------------------

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string Garbage(std::mt19937_64& rng, size_t n) {
  std::string s(n, '\0');
  for (char& c : s) c = static_cast<char>(rng() & 0xff);
  return s;
}

TEST(BadInput, TruncatedAndGarbageUrdfIsAnErrorNamingTheFile) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  const std::string full = ReadText(testing::ModelPath("panda/panda.urdf"));
  ASSERT_GT(full.size(), 1000u);
  int errors = 0;
  for (size_t cut = 0; cut < full.size(); cut += 97) {
    const auto r = LoadUrdfString(full.substr(0, cut), "cut.urdf");
    if (!r.ok()) {
      ++errors;
      EXPECT_EQ(r.error().rfind("cut.urdf", 0), 0u) << r.error();
    }
  }
  EXPECT_GT(errors, 100);
  std::mt19937_64 rng(3);
  for (int i = 0; i < 50; ++i) {
    std::string g = Garbage(rng, 1 + rng() % 4000);
    if (i % 2) g = "<robot name='x'>" + g;  // garbage after a plausible start
    const auto r = LoadUrdfString(g, "garbage.urdf");
    EXPECT_FALSE(r.ok());
    EXPECT_EQ(r.error().rfind("garbage.urdf", 0), 0u) << r.error();
  }
}

TEST(BadInput, TruncatedAndGarbageBvhIsAnErrorNamingFileAndLine) {
  IKOPT_SKIP_WITHOUT_MODELS("bvh_cmu/131_01.bvh");
  const std::string full = ReadText(testing::ModelPath("bvh_cmu/131_01.bvh")).substr(0, 20000);
  for (size_t cut = 0; cut < full.size(); cut += 53) {
    const auto r = ReadBvhString(full.substr(0, cut), "cut.bvh");
    // A cut inside the motion block is a frame-count mismatch or a short line; before it,
    // a truncated hierarchy. Either way an error naming file and line.
    ASSERT_FALSE(r.ok()) << cut;
    EXPECT_EQ(r.error().rfind("cut.bvh:", 0), 0u) << r.error();
  }
  std::mt19937_64 rng(5);
  for (int i = 0; i < 50; ++i) {
    std::string g = Garbage(rng, 1 + rng() % 4000);
    if (i % 2) g = "HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\n" + g;
    const auto r = ReadBvhString(g, "garbage.bvh");
    EXPECT_FALSE(r.ok());
    EXPECT_EQ(r.error().rfind("garbage.bvh:", 0), 0u) << r.error();
  }
}

std::string NestedBvh(int depth, int frames) {
  std::string s = "HIERARCHY\nROOT j0\n{\nOFFSET 0 0 0\nCHANNELS 3 Zrotation Yrotation Xrotation\n";
  for (int i = 1; i < depth; ++i) {
    s += "JOINT j" + std::to_string(i) + "\n{\nOFFSET 0 0.01 0\nCHANNELS 1 Zrotation\n";
  }
  s += "End Site\n{\nOFFSET 0 0.01 0\n}\n";
  for (int i = 0; i < depth; ++i) s += "}\n";
  s += "MOTION\nFrames: " + std::to_string(frames) + "\nFrame Time: 0.01\n";
  for (int f = 0; f < frames; ++f) {
    std::string line = "1 2 3";
    for (int i = 1; i < depth; ++i) line += " 0.5";
    s += line + "\n";
  }
  return s;
}

TEST(BadInput, DeeplyNestedOrHugeBvhIsRejectedOrHandledWithoutRecursion) {
  // Deeper than the limit: an error naming the line, not a stack overflow.
  const auto deep = ReadBvhString(NestedBvh(100000, 0), "deep.bvh");
  ASSERT_FALSE(deep.ok());
  EXPECT_NE(deep.error().find("nested deeper"), std::string::npos) << deep.error();
  EXPECT_EQ(deep.error().rfind("deep.bvh:", 0), 0u) << deep.error();

  // At the limit: a 999-joint chain (1000 levels with its End Site) reads, builds a skeleton, and
  // runs FK + a Jacobian.
  const auto legal = ReadBvhString(NestedBvh(999, 2), "legal.bvh");  // + End Site = 1000
  ASSERT_TRUE(legal.ok()) << legal.error();
  const FigureSkeleton bs = MakeFigureSkeleton(*legal);
  Kinematics kin(*bs.skeleton);
  kin.Update(bs.FrameConfiguration(*legal, 1));
  Eigen::MatrixXd J;
  kin.FrameJacobian(bs.skeleton->GetFrame("j998_end"), &J);
  EXPECT_TRUE(J.allFinite());
  EXPECT_TRUE(kin.FramePosition(bs.skeleton->GetFrame("j998_end")).allFinite());

  // Wide: 20 000 sibling joints under one root.
  std::string wide = "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 0\n";
  for (int i = 0; i < 20000; ++i)
    wide += "JOINT w" + std::to_string(i) + "\n{\nOFFSET 1 0 0\nCHANNELS 0\n}\n";
  wide += "}\nMOTION\nFrames: 1\nFrame Time: 0.01\n\n";
  const auto w = ReadBvhString(wide, "wide.bvh");
  ASSERT_TRUE(w.ok()) << w.error();
  EXPECT_EQ(w->num_joints(), 20001);

  // A frame count far beyond the data: an error, not a giant allocation.
  std::string lying = NestedBvh(3, 1);
  lying.replace(lying.find("Frames: 1"), 9, "Frames: 2000000000000");
  const auto l = ReadBvhString(lying, "lying.bvh");
  ASSERT_FALSE(l.ok());
  EXPECT_EQ(l.error().rfind("lying.bvh:", 0), 0u) << l.error();
  std::string lying2 = NestedBvh(3, 1);
  lying2.replace(lying2.find("Frames: 1"), 9, "Frames: 2000000000");
  const auto l2 = ReadBvhString(lying2, "lying.bvh");
  ASSERT_FALSE(l2.ok());
  EXPECT_EQ(l2.error().rfind("lying.bvh:", 0), 0u) << l2.error();
}

TEST(BadInput, DeepUrdfChainLoadsWithoutRecursionTrouble) {
  std::string urdf = "<robot name='deep'><link name='l0'/>";
  const int n = 3000;
  for (int i = 1; i <= n; ++i) {
    urdf += "<link name='l" + std::to_string(i) + "'/><joint name='j" + std::to_string(i) +
            "' type='continuous'><parent link='l" + std::to_string(i - 1) + "'/><child link='l" +
            std::to_string(i) + "'/><origin xyz='0 0 0.01'/><axis xyz='0 1 0'/></joint>";
  }
  urdf += "</robot>";
  const auto r = LoadUrdfString(urdf, "deep.urdf");
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_EQ(r->num_dofs(), n);
}

// A goal file with one position goal whose fields are given by the caller.
std::string GoalText(const std::string& frame, const std::string& target,
                     const std::string& extra = "") {
  return "{\n  \"goals\": [\n    {\"type\": \"position\",\n     \"frame\": \"" + frame +
         "\",\n     \"target\": " + target + extra + "}\n  ]\n}\n";
}

std::shared_ptr<const Skeleton> DefaultPanda() {
  return std::make_shared<const Skeleton>(LoadDefaultModel());
}

TEST(BadInput, GoalFileErrorsNameFileLineAndField) {
  const auto sk = DefaultPanda();
  ASSERT_TRUE(ParseGoalFile(GoalText("panda_hand", "[0.4, 0, 0.5]"), "ok.json", sk).ok());
  struct Case {
    std::string text, must_contain1, must_contain2;
  };
  const std::vector<Case> cases = {
      {GoalText("panda_hnd", "[0.4, 0, 0.5]"), "bad.json:4", "goals[0].frame"},
      {GoalText("panda_hnd", "[0.4, 0, 0.5]"), "bad.json", "panda_hnd"},
      {GoalText("panda_hand", "[0.4, 1e999, 0.5]"), "bad.json:5",
       "goals[0].target[1]: number out of range"},
      {GoalText("panda_hand", "[0.4, 0.5]"), "bad.json:5", "goals[0].target"},
      {GoalText("panda_hand", "[0.4, 0, 0.5]", ", \"weight\": -1"), "bad.json", "goals[0].weight"},
      {GoalText("panda_hand", "[0.4, 0, 0.5]", ", \"weigth\": 1"), "bad.json", "weigth"},
      {"{\"goals\": [], \"bounds\": {\"panda_joint1\": [1.0, -1.0]}}", "bad.json", "bounds"},
      {"{\"goals\": [], \"bounds\": {\"panda_joint1\": [1e999, 1e999]}}", "bad.json:1",
       "bounds.panda_joint1[0]: number out of range"},
      {"{\"goals\": [], \"locked\": {\"panda_joint9\": 0}}", "bad.json", "panda_joint9"},
      {"{\"goals\": [], \"seed\": [0, 0]}", "bad.json", "seed"},
      {"{\"goals\": [], \"solver\": {\"max_iterations\": -3}}", "bad.json",
       "solver.max_iterations"},
      {"{\"goals\": [], \"linear_constraints\": [{\"joints\": [\"panda_joint1\"], "
       "\"coefficients\": [0], \"rhs\": 1}]}",
       "bad.json", "linear_constraints"},
  };
  for (const Case& c : cases) {
    const auto r = ParseGoalFile(c.text, "bad.json", sk);
    ASSERT_FALSE(r.ok()) << c.text;
    EXPECT_NE(r.error().find(c.must_contain1), std::string::npos) << r.error();
    EXPECT_NE(r.error().find(c.must_contain2), std::string::npos) << r.error();
  }
}

TEST(BadInput, OutOfRangeNumbersInEveryJsonReaderAreErrorsNotExceptions) {
  // nlohmann_json throws out_of_range (not parse_error) for a number such as 1e999; every JSON
  // reader must turn that into an error value naming the file.
  const auto sk = DefaultPanda();
  const std::string overflow = "{\"panda_joint1\": 1e999}";
  EXPECT_NO_THROW({
    const auto goal = ParseGoalFile("{\"goals\": [], \"seed\": " + overflow + "}", "g.json", sk);
    ASSERT_FALSE(goal.ok());
    EXPECT_EQ(goal.error().rfind("g.json:1", 0), 0u) << goal.error();
    const auto seed = ParseJointValues(overflow, "s.json", *sk, sk->MidConfiguration());
    ASSERT_FALSE(seed.ok());
    EXPECT_EQ(seed.error().rfind("s.json", 0), 0u) << seed.error();
    const auto anim = ParseAnimationSpec("{\"goals\": [], \"smoothness\": 1e999}", "a.json");
    ASSERT_FALSE(anim.ok());
    EXPECT_EQ(anim.error().rfind("a.json", 0), 0u) << anim.error();
    const auto clip = ReadBvhString(NestedBvh(2, 1), "two.bvh");
    ASSERT_TRUE(clip.ok()) << clip.error();
    const auto limits = ParseBvhLimits("{\"j1\": {\"Zrotation\": [-1e999, 1]}}", "l.json", *clip);
    ASSERT_FALSE(limits.ok());
    EXPECT_EQ(limits.error().rfind("l.json", 0), 0u) << limits.error();
  });
}

TEST(BadInput, TruncatedAndGarbageGoalFileIsAnErrorNamingTheFile) {
  const auto sk = DefaultPanda();
  const std::string full =
      ReadText(std::string(IKOPT_SOURCE_DIR) + "/tests/fuzz/corpus/goal_file/everything.json");
  ASSERT_TRUE(ParseGoalFile(full, "full.json", sk).ok())
      << ParseGoalFile(full, "full.json", sk).error();
  for (size_t cut = 0; cut + 1 < full.size(); cut += 7) {
    const auto r = ParseGoalFile(full.substr(0, cut), "cut.json", sk);
    ASSERT_FALSE(r.ok()) << cut;
    EXPECT_EQ(r.error().rfind("cut.json", 0), 0u) << r.error();
  }
  std::mt19937_64 rng(9);
  for (int i = 0; i < 50; ++i) {
    std::string g = Garbage(rng, 1 + rng() % 2000);
    if (i % 2) g = "{\"goals\": [" + g;
    const auto r = ParseGoalFile(g, "garbage.json", sk);
    EXPECT_FALSE(r.ok());
    EXPECT_EQ(r.error().rfind("garbage.json", 0), 0u) << r.error();
  }
}

TEST(BadInput, DeeplyNestedOrHugeGoalFileIsHandledWithoutRecursion) {
  const auto sk = DefaultPanda();
  // 100 000 nested arrays where a goal should be: well-formed JSON, absurd content.
  const int depth = 100000;
  const std::string nested =
      "{\"goals\": [" + std::string(depth, '[') + std::string(depth, ']') + "]}";
  const auto r = ParseGoalFile(nested, "nested.json", sk);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().rfind("nested.json", 0), 0u) << r.error().substr(0, 200);
  EXPECT_LT(r.error().size(), 1000u);
  // Many goals: 20 000 position goals parse into 20 000 terms.
  std::string many = "{\"goals\": [";
  for (int i = 0; i < 20000; ++i) {
    many += std::string(i ? "," : "") +
            "{\"type\": \"position\", \"frame\": \"panda_hand\", \"target\": [0.4, 0, 0.5]}";
  }
  many += "]}";
  const auto m = ParseGoalFile(many, "many.json", sk);
  ASSERT_TRUE(m.ok()) << m.error();
  EXPECT_EQ(m->problem.terms().size(), 20000u);
}

TEST(BadInput, DeeplyNestedAnimateAndLimitsFilesAreErrorsWithBoundedMemory) {
  // 100 000 nested arrays where an object should be. The line scan of these readers
  // (io/json_locations) once built a path per level of length O(depth): quadratic memory, the
  // process was killed. Now an error naming the file, and a deep path inside an object still
  // has a line.
  const int depth = 100000;
  const std::string nested = std::string(depth, '[') + std::string(depth, ']');
  const auto anim = ParseAnimationSpec(nested, "deep.json");
  ASSERT_FALSE(anim.ok());
  EXPECT_EQ(anim.error().rfind("deep.json:1: ", 0), 0u) << anim.error().substr(0, 200);
  const auto clip = ReadBvhString(NestedBvh(2, 1), "two.bvh");
  ASSERT_TRUE(clip.ok()) << clip.error();
  const auto limits = ParseBvhLimits(nested, "deep_limits.json", *clip);
  ASSERT_FALSE(limits.ok());
  EXPECT_EQ(limits.error().rfind("deep_limits.json:1: ", 0), 0u) << limits.error().substr(0, 200);
  const std::string in_object =
      "{\n\"goals\": " + std::string(depth, '[') + std::string(depth, ']') + "}";
  const auto anim2 = ParseAnimationSpec(in_object, "deep2.json");
  ASSERT_FALSE(anim2.ok());
  EXPECT_EQ(anim2.error().rfind("deep2.json:2: ", 0), 0u) << anim2.error().substr(0, 200);
}

// ---- finite output for finite but extreme input ---------------------------------------------

void ExpectFiniteEvaluation(const Objective& goal, const Kinematics& kin, const std::string& what) {
  Eigen::VectorXd r;
  Eigen::MatrixXd J;
  EvaluateObjective(goal, kin, &r, &J);
  EXPECT_TRUE(r.allFinite()) << what << ": residual " << r.transpose();
  EXPECT_TRUE(J.allFinite()) << what << ": Jacobian";
  const GoalError e = goal.ErrorOf(r);
  EXPECT_TRUE(std::isfinite(e.position) && std::isfinite(e.rotation) && std::isfinite(e.other))
      << what;
}

TEST(FiniteOutput, EveryRegisteredGoalTypeAtSingularConfigurations) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  // The registry builds goals attained at a configuration; here that configuration is singular:
  // the straight panda (q = 0, outside its limits, which FK does not care about), the mid-limit
  // pose, and the coincident-joint arm. Every factory must build its goal at each of them: a
  // refusal is a failure naming the goal type, never a skipped case (both skeletons have mass,
  // so even the support polygon has all it needs).
  const auto panda = Panda();
  const auto coincident = CoincidentArm();
  const std::vector<testing::GoalFactory> factories = testing::AllGoalFactories();
  constexpr int kRepetitions = 4;
  std::mt19937_64 rng(11);
  std::map<std::string, int> checked;  // goal type -> goals built and evaluated
  int cases = 0;
  for (const auto& sk : {panda, coincident}) {
    ASSERT_TRUE(sk->has_mass()) << sk->name();
    Kinematics kin(*sk), moved(*sk);
    for (const Eigen::VectorXd& q : {sk->ZeroConfiguration(), sk->MidConfiguration()}) {
      kin.Update(q);
      // A perturbed configuration, where the goals are no longer attained.
      moved.Update(q + Eigen::VectorXd::Constant(q.size(), 1e-9));
      ++cases;
      for (const testing::GoalFactory& factory : factories) {
        const std::string what = sk->name() + " " + factory.type;
        for (int rep = 0; rep < kRepetitions; ++rep) {
          ObjectivePtr goal;
          try {
            goal = factory.make(*sk, kin, rng);
          } catch (const std::invalid_argument& e) {
            ADD_FAILURE() << what << ": the factory refused to build a goal: " << e.what();
            continue;
          }
          ASSERT_NE(goal, nullptr) << what;
          EXPECT_EQ(goal->type(), factory.type);
          ExpectFiniteEvaluation(*goal, kin, what);
          ExpectFiniteEvaluation(*goal, moved, what + " moved");
          ++checked[factory.type];
        }
      }
    }
  }
  // Every goal type of the registry, in every case, every repetition.
  ASSERT_GE(factories.size(), 15u);
  EXPECT_EQ(checked.size(), factories.size());
  for (const testing::GoalFactory& factory : factories) {
    EXPECT_EQ(checked[factory.type], cases * kRepetitions) << factory.type;
  }
}

TEST(FiniteOutput, HandBuiltDegenerateGoals) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  const auto sk = Panda();
  const FrameId hand = sk->GetFrame("panda_hand");
  const FrameId base = sk->root_frame();
  Kinematics kin(*sk);
  kin.Update(sk->ZeroConfiguration());  // the straight, singular arm
  const Eigen::Vector3d p = kin.FramePosition(hand);
  const Eigen::Matrix3d R = kin.FrameRotation(hand);
  const Eigen::Matrix3d half_turn_z =
      R * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d half_turn_x =
      R * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  Eigen::Isometry3d X_half = Eigen::Isometry3d::Identity();
  X_half.linear() = half_turn_x;
  X_half.translation() = p;
  std::vector<std::pair<std::string, ObjectivePtr>> goals = {
      {"position at the frame origin", std::make_shared<PositionGoal>(*sk, hand, p)},
      {"position 1e6 m away",
       std::make_shared<PositionGoal>(*sk, hand, Eigen::Vector3d(1e6, -1e6, 1e6))},
      {"position at world origin of root",
       std::make_shared<PositionGoal>(*sk, base, Eigen::Vector3d::Zero())},
      {"orientation half turn z", std::make_shared<OrientationGoal>(*sk, hand, half_turn_z)},
      {"orientation half turn x", std::make_shared<OrientationGoal>(*sk, hand, half_turn_x)},
      {"orientation exact", std::make_shared<OrientationGoal>(*sk, hand, R)},
      {"pose half turn", std::make_shared<PoseGoal>(*sk, hand, X_half)},
      {"pose tiny length scale", std::make_shared<PoseGoal>(*sk, hand, X_half, 1e-300)},
      {"vector pair half turn z",
       std::make_shared<VectorPairOrientationGoal>(*sk, hand, half_turn_z)},
      {"aim at its own origin", std::make_shared<AimGoal>(*sk, hand, Eigen::Vector3d::UnitZ(), p)},
      {"aim at epsilon",
       std::make_shared<AimGoal>(*sk, hand, Eigen::Vector3d::UnitZ(),
                                 p + Eigen::Vector3d(AimGoal::kMinDistance, 0, 0))},
      {"aim tiny axis", std::make_shared<AimGoal>(*sk, hand, Eigen::Vector3d(1e-11, 0, 0),
                                                  p + Eigen::Vector3d(0, 0, 1))},
      {"direction antiparallel",
       std::make_shared<DirectionGoal>(*sk, hand, Eigen::Vector3d::UnitZ(),
                                       -(R * Eigen::Vector3d::UnitZ()))},
      {"distance to itself, exact 0",
       std::make_shared<DistanceGoal>(*sk, hand, Eigen::Vector3d::Zero(), hand,
                                      Eigen::Vector3d::Zero(), 0.0, 0.0)},
      {"distance to itself, at least 0.1",
       std::make_shared<DistanceGoal>(*sk, hand, Eigen::Vector3d::Zero(), hand,
                                      Eigen::Vector3d::Zero(), 0.1)},
      {"distance coincident frames",
       std::make_shared<DistanceGoal>(*sk, hand, Eigen::Vector3d::Zero(),
                                      sk->GetFrame("panda_link8"), Eigen::Vector3d::Zero(), 0.2,
                                      0.2)},
      {"line through the point",
       std::make_shared<LineGoal>(*sk, hand, p, Eigen::Vector3d(1e-9, 0, 0))},
      {"plane through the point",
       std::make_shared<PlaneGoal>(*sk, hand, Eigen::Vector3d::UnitZ(), p.z())},
      {"half space boundary",
       std::make_shared<HalfSpaceGoal>(*sk, hand, Eigen::Vector3d::UnitZ(), p.z())},
      {"posture at rest",
       std::make_shared<PostureGoal>(*sk, sk->ZeroConfiguration(),
                                     Eigen::VectorXd::Constant(sk->num_dofs(), 1e300))},
      {"smoothness at previous",
       std::make_shared<SmoothnessGoal>(*sk, sk->ZeroConfiguration(), 1.0)},
      {"limit avoidance at the limit", std::make_shared<JointLimitAvoidanceGoal>(*sk, 0.5, 1.0)},
      {"banded at its edge",
       std::make_shared<BandedGoal>(std::make_shared<PositionGoal>(*sk, hand, p),
                                    Eigen::Vector3d(0.0, 1e-300, 1e300))},
  };
  if (sk->has_mass()) {
    // Support polygon with the centre of mass exactly on a vertex of the polygon.
    const Eigen::Vector3d c = kin.CenterOfMass();
    goals.push_back(
        {"support polygon, COM on a vertex",
         std::make_shared<SupportPolygonGoal>(
             *sk, std::vector<Eigen::Vector3d>{Eigen::Vector3d(c.x(), c.y(), 0),
                                               Eigen::Vector3d(c.x() + 0.1, c.y(), 0),
                                               Eigen::Vector3d(c.x(), c.y() + 0.1, 0)})});
  }
  // Configurations: the straight arm, joints exactly at a limit, and the mid pose.
  Eigen::VectorXd at_limit = sk->upper_limits();
  for (const auto& [what, goal] : goals) {
    for (const Eigen::VectorXd& q : {sk->ZeroConfiguration(), at_limit, sk->MidConfiguration()}) {
      kin.Update(q);
      ExpectFiniteEvaluation(*goal, kin, what);
    }
  }
  // Every solver on the degenerate goals returns finite numbers.
  for (const std::string& solver_name : SolverNames()) {
    for (const auto& [what, goal] : goals) {
      Problem problem(sk);
      problem.AddGoal(goal, 1.0, what);
      problem.set_seed(
          sk->lower_limits().cwiseMax(sk->ZeroConfiguration()).cwiseMin(sk->upper_limits()));
      SolverOptions o;
      o.max_iterations = 20;
      o.max_restarts = 1;
      const SolveResult r = MakeSolver(solver_name)->Solve(problem, o);
      ExpectFiniteResult(r, solver_name + " " + what);
      EXPECT_NE(r.status, SolveStatus::kInvalidInput)
          << solver_name << " " << what << ": " << r.message;
    }
  }
}

}  // namespace
}  // namespace ikopt
