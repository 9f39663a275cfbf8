// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Priority levels (SolverOptions::priorities, Term::priority; solver/level_refinement.h): a
// preference at a lower level never disturbs the goals above it, whatever its weight; the
// answer equals the "goals as hard constraints" reference; several levels on a humanoid;
// linear constraints and locked joints hold at every level; the weighted mode is the old sum;
// restarts per level: a lower level's goals unmet after the refinement are met from another
// level-0 solution.
#include <gtest/gtest.h>

#include <Eigen/SVD>

#include <cmath>
#include <random>

#include "collision/allowed_pairs.h"
#include "collision/collision_model.h"
#include "io/goal_file.h"
#include "objectives/collision_goal.h"
#include "io/urdf_loader.h"
#include "objectives/pose_goal.h"
#include "objectives/position_goal.h"
#include "objectives/posture_goal.h"
#include "solver/batch.h"
#include "solver/problem_evaluator.h"
#include "skeleton/kinematics.h"
#include "skeleton/two_link.h"
#include "solver/solver.h"
#include "tests/support/test_support.h"

namespace ikopt {
namespace {

std::shared_ptr<const Skeleton> DefaultPanda() {
  static const auto sk = std::make_shared<const Skeleton>(LoadDefaultModel());
  return sk;
}

// data/goals/panda_reach.json with the posture weight replaced.
GoalFile PandaReach(double posture_weight, const std::string& file = "panda_reach.json") {
  Expected<GoalFile> f =
      ReadGoalFile(std::string(IKOPT_SOURCE_DIR) + "/data/goals/" + file, DefaultPanda());
  EXPECT_TRUE(f.ok()) << f.error();
  GoalFile g = std::move(f.value());
  for (Term& t : g.problem.mutable_terms()) {
    if (t.objective->type() == "posture") t.weight = posture_weight;
  }
  return g;
}

const TermReport& TermNamed(const SolveResult& r, const std::string& name) {
  for (const TermReport& t : r.terms) {
    if (t.name == name) return t;
  }
  ADD_FAILURE() << "no term " << name;
  return r.terms.front();
}

TEST(Priorities, PostureOfAnyWeightNeverDisturbsThePose) {
  // The reference: the pose as a hard constraint, the posture the cost (NLopt SLSQP).
  GoalFile hard = PandaReach(1.0, "panda_reach_hard.json");
  const SolveResult ref = MakeSolver("default")->Solve(hard.problem, hard.options);
  ASSERT_TRUE(ref.converged()) << ref.message;
  const double ref_posture = TermNamed(ref, "rest").residual.squaredNorm();

  Eigen::VectorXd q_first;
  for (double w : {1e-6, 1e-3, 1.0, 1e3}) {
    SCOPED_TRACE("posture weight " + std::to_string(w));
    GoalFile g = PandaReach(w);
    ASSERT_EQ(g.options.priorities, Priorities::kLexicographic);  // the default
    const SolveResult r = MakeSolver("default")->Solve(g.problem, g.options);
    ASSERT_TRUE(r.converged()) << r.message;
    EXPECT_EQ(r.restarts, 0);  // one attempt
    const TermReport& pose = TermNamed(r, "reach");
    EXPECT_EQ(pose.level, 0);
    EXPECT_EQ(TermNamed(r, "rest").level, 1);
    EXPECT_LE(pose.error.position, 1e-6);
    EXPECT_LE(pose.error.rotation, 1e-6);
    ASSERT_EQ(r.levels.size(), 2u);
    EXPECT_TRUE(r.levels[0].converged);
    EXPECT_TRUE(r.levels[1].converged);  // stationary within the pose's solutions
    EXPECT_GT(r.levels[1].iterations, 0);
    const double posture = TermNamed(r, "rest").residual.squaredNorm();
    EXPECT_NEAR(posture, ref_posture, 0.01 * ref_posture);
    // Weights matter only inside a level: the same answer for every posture weight.
    if (q_first.size() == 0) {
      q_first = r.q;
    } else {
      EXPECT_LE((r.q - q_first).cwiseAbs().maxCoeff(), 1e-6);
    }
  }
}

TEST(Priorities, EveryBackendSolvesLevelZeroThenTheSameRefinement) {
  // The attempts see level 0 only, whichever backend runs them; the refinement is shared.
  GoalFile g = PandaReach(1.0);
  const SolveResult lm = MakeSolver("lm")->Solve(g.problem, g.options);
  ASSERT_TRUE(lm.converged()) << lm.message;
  const double posture = TermNamed(lm, "rest").residual.squaredNorm();
  for (const char* name : {"ceres", "nlopt", "dls", "sdls"}) {
    SCOPED_TRACE(name);
    const SolveResult r = MakeSolver(name)->Solve(g.problem, g.options);
    ASSERT_TRUE(r.converged()) << r.message;
    EXPECT_EQ(r.restarts, 0);
    EXPECT_LE(TermNamed(r, "reach").error.position, 1e-6);
    EXPECT_NEAR(TermNamed(r, "rest").residual.squaredNorm(), posture, 1e-6 * posture);
    EXPECT_LE((r.q - lm.q).cwiseAbs().maxCoeff(), 1e-5);
  }
}

// The refined posture is stationary on the pose's solution set: at every answer with no joint at
// a bound, the posture's gradient g has (almost) no component along the null space Z of the
// pose Jacobian, |Zᵀg| ≤ 1e-2 |g| (at the level-0 answer it is of the order of |g|; the stop
// at a predicted gain of 1e-8 of the cost leaves up to ~3e-3). Random reachable targets from the
// mid-limit seed, as `ikopt bench --posture 1`. The refinement once stopped at ~5 % of such
// answers with |Zᵀg| up to 0.3 |g|: its stop test read the gain predicted without the learnt
// curvature (negative where the self-motion makes the posture concave) and took a step the
// bounds cut for a sign of stationarity.
void ExpectStationaryPostures(const std::shared_ptr<const Skeleton>& sk,
                              const std::string& tip_name, int targets, std::uint64_t seed) {
  Kinematics kin(*sk);
  std::mt19937_64 rng(seed);
  const FrameId tip = sk->GetFrame(tip_name);
  const int n = sk->num_dofs();
  int checked = 0, worst_i = -1;
  double worst = 0.0;
  for (int i = 0; i < targets; ++i) {
    kin.Update(testing::RandomConfiguration(*sk, rng));
    Problem p(sk);
    p.AddGoal(std::make_shared<PoseGoal>(*sk, tip, kin.FramePose(tip)), 1.0, "tip");
    p.AddGoal(std::make_shared<PostureGoal>(*sk, sk->MidConfiguration(), Eigen::VectorXd::Ones(n)),
              1.0, "posture");
    p.set_seed(sk->MidConfiguration());
    const SolverOptions o;
    const SolveResult r = MakeSolver("default")->Solve(p, o);
    ASSERT_TRUE(r.converged()) << i << ": " << r.message;
    ASSERT_EQ(r.levels.size(), 2u);
    bool at_bound = false;
    for (int d = 0; d < n; ++d) {
      at_bound = at_bound || r.q[d] <= p.bounds().lower()[d] + 1e-6 ||
                 r.q[d] >= p.bounds().upper()[d] - 1e-6;
    }
    if (at_bound) continue;
    ProblemEvaluator ev(p, o);
    ASSERT_TRUE(ev.error().empty()) << ev.error();
    ev.set_active_levels(2);
    Eigen::VectorXd res;
    Eigen::MatrixXd J;
    ASSERT_TRUE(ev.Evaluate(ev.Reduce(r.q), &res, &J));
    const int m0 = ev.level_begin(1), m1 = ev.level_begin(2) - m0;
    const Eigen::VectorXd g = J.middleRows(m0, m1).transpose() * res.segment(m0, m1);
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(J.topRows(m0), Eigen::ComputeFullV);
    const int rank = static_cast<int>(svd.rank());
    const Eigen::MatrixXd Z = svd.matrixV().rightCols(J.cols() - rank);
    // Near a singular configuration of the pose (σ_min/σ_max < 3e-3) its solution set is not a
    // smooth manifold and no step that keeps the pose is long enough: those answers are left out.
    const double sv = svd.singularValues()[rank - 1] / svd.singularValues()[0];
    if (sv < 3e-3) continue;
    const double s = (Z.transpose() * g).norm() / std::max(g.norm(), 1e-300);
    if (s > worst) {
      worst = s;
      worst_i = i;
    }
    ++checked;
  }
  EXPECT_GT(checked, targets / 2);
  EXPECT_LE(worst, 1e-2) << "target " << worst_i << " of " << targets << " on " << tip_name;
}

TEST(Priorities, RefinedPostureIsStationaryOnThePoseSolutions) {
  ExpectStationaryPostures(DefaultPanda(), "panda_link8", 150, 31);
}

TEST(Priorities, RefinedPostureIsStationaryOnThePoseSolutionsOfIiwa14) {
  IKOPT_SKIP_WITHOUT_MODELS("iiwa14/iiwa14_no_collision.urdf");
  ExpectStationaryPostures(
      std::make_shared<const Skeleton>(testing::LoadModel("iiwa14/iiwa14_no_collision.urdf")),
      "iiwa_link_ee", 150, 32);
}

TEST(Priorities, BatchesAreIdenticalForAnyThreadCount) {
  // Determinism: random pose targets with a level-1 posture, 1 and 2 threads, bit for bit.
  const auto sk = DefaultPanda();
  Kinematics kin(*sk);
  std::mt19937_64 rng(7);
  std::vector<Problem> problems;
  for (int i = 0; i < 40; ++i) {
    kin.Update(testing::RandomConfiguration(*sk, rng));
    const FrameId tip = sk->GetFrame("panda_link8");
    Problem p(sk);
    p.AddGoal(std::make_shared<PoseGoal>(*sk, tip, kin.FramePose(tip)), 1.0, "tip");
    p.AddGoal(std::make_shared<PostureGoal>(*sk, sk->MidConfiguration(),
                                            Eigen::VectorXd::Ones(sk->num_dofs())),
              1.0, "posture");
    problems.push_back(std::move(p));
  }
  SolverOptions o;
  o.max_restarts = 20;
  const std::vector<SolveResult> one = SolveBatch(problems, o, "default", 1);
  const std::vector<SolveResult> two = SolveBatch(problems, o, "default", 2);
  int refined = 0;
  for (size_t i = 0; i < problems.size(); ++i) {
    EXPECT_EQ(one[i].q, two[i].q) << i;
    EXPECT_EQ(one[i].iterations, two[i].iterations) << i;
    if (one[i].levels.size() == 2 && one[i].levels[1].iterations > 0) ++refined;
  }
  EXPECT_GT(refined, 30);
}

TEST(Priorities, WeightedModeIsTheOldSingleSum) {
  // In one weighted sum a posture of weight 1 pulls the pose far off its target: the solve
  // cannot converge; lexicographic levels converge on the same file.
  GoalFile g = PandaReach(1.0);
  g.options.priorities = Priorities::kWeighted;
  g.options.max_restarts = 3;
  const SolveResult weighted = MakeSolver("default")->Solve(g.problem, g.options);
  EXPECT_FALSE(weighted.converged());
  EXPECT_GT(TermNamed(weighted, "reach").error.position, 1e-3);
  ASSERT_EQ(weighted.levels.size(), 1u);
  EXPECT_EQ(TermNamed(weighted, "rest").level, 0);
  g.options.priorities = Priorities::kLexicographic;
  EXPECT_TRUE(MakeSolver("default")->Solve(g.problem, g.options).converged());
}

TEST(Priorities, OneLevelSolvesExactlyAsWeighted) {
  // Without preferences every term is at level 0: the two modes are the same computation.
  GoalFile g = PandaReach(1.0);
  g.problem.mutable_terms().pop_back();  // the posture
  const SolveResult a = MakeSolver("default")->Solve(g.problem, g.options);
  g.options.priorities = Priorities::kWeighted;
  const SolveResult b = MakeSolver("default")->Solve(g.problem, g.options);
  ASSERT_TRUE(a.converged());
  EXPECT_EQ(a.q, b.q);
  EXPECT_EQ(a.iterations, b.iterations);
}

TEST(Priorities, AtlasFeetStayExactWhateverTheHandWeights) {
  IKOPT_SKIP_WITHOUT_MODELS("atlas/atlas_minimal_contact.urdf");
  const auto sk = std::make_shared<const Skeleton>(
      testing::LoadModel("atlas/atlas_minimal_contact.urdf", /*floating_base=*/true));
  Kinematics kin(*sk);
  const Eigen::VectorXd seed = sk->MidConfiguration();
  kin.Update(seed);
  const FrameId lf = sk->GetFrame("l_foot"), rf = sk->GetFrame("r_foot");
  const FrameId lh = sk->GetFrame("l_hand"), rh = sk->GetFrame("r_hand");
  ASSERT_TRUE(lf.valid() && rf.valid() && lh.valid() && rh.valid());
  // Hands: targets 3 m out to the sides, out of reach with the feet held.
  const Eigen::Vector3d lh_target = kin.FramePose(lh).translation() + Eigen::Vector3d(0, 3, 0);
  const Eigen::Vector3d rh_target = kin.FramePose(rh).translation() + Eigen::Vector3d(0, -3, 1);
  const Eigen::Isometry3d lf_pose = kin.FramePose(lf), rf_pose = kin.FramePose(rf);

  auto solve = [&](double w_left, double w_right) {
    Problem p(sk);
    // (AddGoal's Term& is valid until the next AddGoal: set each priority right away.)
    p.AddGoal(std::make_shared<PoseGoal>(*sk, lf, lf_pose), 1.0, "left foot").priority = 0;
    p.AddGoal(std::make_shared<PoseGoal>(*sk, rf, rf_pose), 1.0, "right foot").priority = 0;
    p.AddGoal(std::make_shared<PositionGoal>(*sk, lh, lh_target), w_left, "left hand").priority = 1;
    p.AddGoal(std::make_shared<PositionGoal>(*sk, rh, rh_target), w_right, "right hand").priority =
        1;
    p.AddGoal(std::make_shared<PostureGoal>(*sk, seed, Eigen::VectorXd::Ones(sk->num_dofs())),
              1.0, "posture")
        .priority = 2;
    p.set_seed(seed);
    SolverOptions o;
    o.max_restarts = 2;
    return MakeSolver("default")->Solve(p, o);
  };
  for (auto [wl, wr] : {std::pair{1.0, 1.0}, std::pair{1.0, 1e3}, std::pair{1e3, 1e-3}}) {
    SCOPED_TRACE("hand weights " + std::to_string(wl) + ", " + std::to_string(wr));
    const SolveResult r = solve(wl, wr);
    ASSERT_NE(r.status, SolveStatus::kInvalidInput) << r.message;
    ASSERT_EQ(r.levels.size(), 3u);
    EXPECT_EQ(r.status, SolveStatus::kBestEffort) << r.message;  // the hands cannot reach
    EXPECT_TRUE(r.levels[0].converged);
    EXPECT_FALSE(r.levels[1].converged);
    for (const char* foot : {"left foot", "right foot"}) {
      EXPECT_LE(TermNamed(r, foot).error.position, 1e-6) << foot;
      EXPECT_LE(TermNamed(r, foot).error.rotation, 1e-6) << foot;
    }
    // The hands get as close as the held feet allow: the level's weighted cost falls far
    // below its value at the seed, and the hand of the larger weight comes closer.
    const double left = TermNamed(r, "left hand").error.position;
    const double right = TermNamed(r, "right hand").error.position;
    const double seed_cost = wl * 9.0 + wr * 10.0;
    EXPECT_LT(r.levels[1].cost, 0.8 * seed_cost);
    if (wl >= wr) {
      EXPECT_LT(left, 3.0 - 0.2);
    }
    if (wr >= wl) {
      EXPECT_LT(right, std::sqrt(10.0) - 0.2);
    }
    EXPECT_GT(r.levels[1].iterations, 0);
    EXPECT_LE(r.max_constraint_violation, 0.0);
  }
}

// Held rows that depend on each other (the same foot goal twice at level 0) on a problem with
// more variables than the arm path takes (Atlas, 36): the refinement's range-space step keeps
// the independent rows (multipliers 0 on the others) and answers as for the single goal of the
// summed weight (the same cost, ½ w |r|² twice), whose held rows are independent.
TEST(Priorities, DependentHeldRowsOnAFigureGiveTheAnswerOfTheSingleGoal) {
  IKOPT_SKIP_WITHOUT_MODELS("atlas/atlas_minimal_contact.urdf");
  const auto sk = std::make_shared<const Skeleton>(
      testing::LoadModel("atlas/atlas_minimal_contact.urdf", /*floating_base=*/true));
  ASSERT_GT(sk->num_dofs(), 16);
  Kinematics kin(*sk);
  const Eigen::VectorXd seed = sk->MidConfiguration();
  kin.Update(seed);
  const FrameId lf = sk->GetFrame("l_foot"), rf = sk->GetFrame("r_foot");
  const FrameId lh = sk->GetFrame("l_hand");
  ASSERT_TRUE(lf.valid() && rf.valid() && lh.valid());
  const Eigen::Isometry3d lf_pose = kin.FramePose(lf), rf_pose = kin.FramePose(rf);
  // Out of reach with the feet held: level 1 (the hand alone, no diagonal rows) is refined to
  // stationarity by the dense range-space step.
  const Eigen::Vector3d lh_target = kin.FramePose(lh).translation() + Eigen::Vector3d(0.3, 2, 0.5);
  auto solve = [&](bool duplicated) {
    Problem p(sk);
    p.AddGoal(std::make_shared<PoseGoal>(*sk, lf, lf_pose), duplicated ? 1.0 : 2.0, "left foot")
        .priority = 0;
    if (duplicated) {
      p.AddGoal(std::make_shared<PoseGoal>(*sk, lf, lf_pose), 1.0, "left foot again").priority = 0;
    }
    p.AddGoal(std::make_shared<PoseGoal>(*sk, rf, rf_pose), 1.0, "right foot").priority = 0;
    p.AddGoal(std::make_shared<PositionGoal>(*sk, lh, lh_target), 1.0, "left hand").priority = 1;
    p.set_seed(seed);
    SolverOptions o;
    o.max_restarts = 0;
    return MakeSolver("default")->Solve(p, o);
  };
  const SolveResult once = solve(false), twice = solve(true);
  for (const SolveResult* r : {&once, &twice}) {
    ASSERT_NE(r->status, SolveStatus::kInvalidInput) << r->message;
    ASSERT_EQ(r->levels.size(), 2u);
    EXPECT_TRUE(r->levels[0].converged);
    EXPECT_GT(r->levels[1].iterations, 0);
    for (const char* foot : {"left foot", "right foot"}) {
      EXPECT_LE(TermNamed(*r, foot).error.position, 1e-6) << foot;
      EXPECT_LE(TermNamed(*r, foot).error.rotation, 1e-6) << foot;
    }
  }
  EXPECT_LT(once.levels[1].cost, 0.9 * (lh_target - kin.FramePose(lh).translation()).squaredNorm());
  EXPECT_NEAR(twice.levels[1].cost, once.levels[1].cost, 1e-6 * once.levels[1].cost);
  EXPECT_LE((twice.q - once.q).cwiseAbs().maxCoeff(), 1e-4);
}

TEST(Priorities, LinearConstraintsAndLockedJointsHoldAtEveryLevel) {
  GoalFile g = PandaReach(1.0);
  const Skeleton& sk = *DefaultPanda();
  g.problem.bounds().Lock(sk, "panda_joint7", 0.5);
  g.problem.linear_constraints().Add(sk, "couple", {"panda_joint1", "panda_joint3"}, {1.0, -1.0},
                                     LinearConstraint::Sense::kEqual, 0.0);
  g.problem.linear_constraints().Add(sk, "cap", {"panda_joint5"}, {1.0},
                                     LinearConstraint::Sense::kLessEqual, -0.05);
  const SolveResult r = MakeSolver("default")->Solve(g.problem, g.options);
  ASSERT_NE(r.status, SolveStatus::kInvalidInput) << r.message;
  ASSERT_EQ(r.levels.size(), 2u);
  EXPECT_EQ(r.q[sk.GetDof("panda_joint7")], 0.5);
  EXPECT_LE(std::abs(r.q[sk.GetDof("panda_joint1")] - r.q[sk.GetDof("panda_joint3")]), 1e-9);
  EXPECT_LE(r.q[sk.GetDof("panda_joint5")], -0.05 + 1e-9);
  EXPECT_LE(r.max_constraint_violation, 1e-9);
  if (r.converged()) {
    EXPECT_LE(TermNamed(r, "reach").error.position, 1e-5);
  }
}

TEST(Priorities, GoalFileFieldsAndTheirErrors) {
  auto parse = [](const std::string& goals, const std::string& solver = "") {
    return ParseGoalFile("{\"goals\": [" + goals + "]" + solver + "}", "p.json", DefaultPanda());
  };
  const std::string pose =
      R"({"type": "position", "frame": "panda_link8", "target": [0.4, 0, 0.5])";
  Expected<GoalFile> ok = parse(pose + R"(, "priority": 3})",
                                R"(, "solver": {"priorities": "weighted"})");
  ASSERT_TRUE(ok.ok()) << ok.error();
  EXPECT_EQ(ok->problem.terms()[0].priority, 3);
  EXPECT_EQ(ok->options.priorities, Priorities::kWeighted);
  EXPECT_EQ(parse(pose + "}")->problem.terms()[0].priority, -1);  // automatic

  Expected<GoalFile> neg = parse(pose + R"(, "priority": -1})");
  ASSERT_FALSE(neg.ok());
  EXPECT_NE(neg.error().find("goals[0].priority"), std::string::npos) << neg.error();
  EXPECT_FALSE(parse(pose + R"(, "priority": 1.5})").ok());
  EXPECT_FALSE(parse(pose + R"(, "priority": 100000})").ok());
  Expected<GoalFile> hard = parse(pose + R"(, "hard": true, "priority": 0})");
  ASSERT_FALSE(hard.ok());
  EXPECT_NE(hard.error().find("goals[0].priority"), std::string::npos) << hard.error();
  Expected<GoalFile> mode = parse(pose + "}", R"(, "solver": {"priorities": "strict"})");
  ASSERT_FALSE(mode.ok());
  EXPECT_NE(mode.error().find("solver.priorities"), std::string::npos) << mode.error();
}

TEST(Priorities, ATermPriorityOutOfRangeIsInvalidInput) {
  GoalFile g = PandaReach(1.0);
  g.problem.mutable_terms()[1].priority = kMaxPriority + 1;
  const SolveResult r = MakeSolver("default")->Solve(g.problem, g.options);
  EXPECT_EQ(r.status, SolveStatus::kInvalidInput);
  EXPECT_NE(r.message.find("rest.priority"), std::string::npos) << r.message;
}

TEST(Priorities, RestartsFindALevelZeroSolutionWhoseRefinementMeetsTheLowerGoals) {
  // A planar two-link arm reaching a point has two solutions (elbow up, elbow down) and no null
  // space, so the refinement cannot move off the one level 0 found. A sphere obstacle sits at
  // the elbow of the branch the seed leads to; the collision goal keeping the elbow clear is at
  // level 1. Without restarts the answer is that branch, reported best-effort (level 1 unmet);
  // with them, the driver solves level 0 again from random starts and returns the other branch.
  const double L1 = 1.0, L2 = 1.0;
  const Eigen::Vector2d target(1.2, 0.6);
  const TwoLinkSolution two = SolveTwoLink(L1, L2, target);
  ASSERT_EQ(two.status, TwoLinkStatus::kTwoSolutions);
  auto sk = std::make_shared<const Skeleton>(MakePlanarTwoLinkSkeleton(L1, L2));
  const auto elbow = [&](const TwoLinkAngles& a) {
    return Eigen::Vector3d(L1 * std::cos(a.theta1), L1 * std::sin(a.theta1), 0.0);
  };
  const TwoLinkAngles blocked = two.branches[0], open = two.branches[1];
  ASSERT_GT((elbow(blocked) - elbow(open)).norm(), 0.5);

  auto model = std::make_shared<CollisionModel>();
  PlacedShape ball;
  ball.shape = Shape::Sphere(0.05);  // about the elbow (link2's origin)
  model->AddShape("link2", sk->GetFrame("link2"), ball);
  CollisionGoalOptions co;
  co.self = false;
  co.margin = 0.01;
  CollisionObstacle obstacle;
  obstacle.name = "post";
  obstacle.shape = Shape::Sphere(0.15);
  obstacle.X_PS.translation() = elbow(blocked);
  co.obstacles.push_back(obstacle);
  const AllowedCollisionMatrix allowed = ComputeAllowedCollisions(*sk, *model);
  auto collision = std::make_shared<const CollisionGoal>(*sk, model, allowed, co);

  Problem problem(sk);
  problem.AddGoal(std::make_shared<const PositionGoal>(
                      *sk, sk->GetFrame("tip"), Eigen::Vector3d(target.x(), target.y(), 0.0)),
                  1.0, "reach");
  problem.AddGoal(collision, 1.0, "clear").priority = 1;
  problem.set_seed(Eigen::Vector2d(blocked.theta1 + 0.05, blocked.theta2 - 0.05));
  auto solver = MakeSolver("default");
  Kinematics kin(*sk);
  const auto elbow_at = [&](const Eigen::VectorXd& q) {
    kin.Update(q);
    return kin.FramePosition(sk->GetFrame("link2"));
  };

  SolverOptions once;
  once.max_restarts = 0;
  const SolveResult stuck = solver->Solve(problem, once);
  EXPECT_EQ(stuck.status, SolveStatus::kBestEffort) << stuck.message;
  ASSERT_EQ(stuck.levels.size(), 2u);
  EXPECT_TRUE(stuck.levels[0].converged);
  EXPECT_FALSE(stuck.levels[1].converged);
  EXPECT_LT((elbow_at(stuck.q) - elbow(blocked)).norm(), 1e-4);
  ASSERT_TRUE(stuck.collision.has_value());
  EXPECT_LT(stuck.collision->distance, 0.0);

  const SolveResult r = solver->Solve(problem, SolverOptions{});
  ASSERT_EQ(r.status, SolveStatus::kConverged) << r.message;
  EXPECT_NE(r.message.find("every level's goals met after"), std::string::npos) << r.message;
  EXPECT_GE(r.restarts, 1);
  EXPECT_TRUE(r.levels[0].converged);
  EXPECT_TRUE(r.levels[1].converged);
  EXPECT_LT((elbow_at(r.q) - elbow(open)).norm(), 1e-4);
  kin.Update(r.q);
  EXPECT_LT((kin.FramePosition(sk->GetFrame("tip")) -
             Eigen::Vector3d(target.x(), target.y(), 0.0)).norm(), 1e-6);
  ASSERT_TRUE(r.collision.has_value());
  EXPECT_GE(r.collision->distance, co.margin - 1e-6);
  // Deterministic: the same problem and seed give the same answer bit for bit.
  const SolveResult again = MakeSolver("default")->Solve(problem, SolverOptions{});
  EXPECT_EQ(again.q, r.q);
  EXPECT_EQ(again.restarts, r.restarts);
}

}  // namespace
}  // namespace ikopt
