// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// The collision goal (objectives/collision_goal.h): the hinge, the analytic Jacobian against
// central differences on the Panda (mesh hulls) and iiwa14 (primitives), the broad phase, the
// error report, the goal-file block, and the table demo (checked by FCL on the original meshes).
#include <gtest/gtest.h>

#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "bench/fcl_collision_check.h"
#include "collision/link_distance.h"
#include "io/collision_loader.h"
#include "io/goal_file.h"
#include "objectives/collision_goal.h"
#include "objectives/gradient_check.h"
#include "objectives/position_goal.h"
#include "solver/solver.h"
#include "support/test_support.h"

namespace ikopt {
namespace {

using testing::LoadModel;
using testing::ModelPath;

struct Loaded {
  std::shared_ptr<const Skeleton> skeleton;
  CollisionSetup setup;
};

Loaded Load(const std::string& model) {
  Loaded l;
  l.skeleton = std::make_shared<const Skeleton>(LoadModel(model));
  CollisionLoadOptions o;
  o.pairs.samples = 0;  // keep every non-adjacent pair: more pairs to check the gradient on
  o.pairs.default_pose = false;
  auto s = LoadUrdfCollision(ModelPath(model), *l.skeleton, o);
  if (!s.ok()) throw std::runtime_error(s.error());
  l.setup = std::move(s).value();
  return l;
}

TEST(CollisionGoal, HingeIsC1AndZeroBeyondTheBand) {
  const double b = 0.01;
  double d0 = 1.0, d1 = 1.0;
  EXPECT_EQ(CollisionGoal::Hinge(-b, b, &d0), 0.0);
  EXPECT_EQ(d0, 0.0);
  EXPECT_EQ(CollisionGoal::Hinge(-2 * b, b, &d0), 0.0);
  EXPECT_NEAR(CollisionGoal::Hinge(b, b, &d1), b, 1e-15);
  EXPECT_NEAR(d1, 1.0, 1e-15);
  EXPECT_NEAR(CollisionGoal::Hinge(0.0, b), b / 4, 1e-15);
  EXPECT_NEAR(CollisionGoal::Hinge(0.3, b), 0.3, 1e-15);
  // The derivative matches the difference quotient inside the band.
  for (double s : {-0.009, -0.003, 0.0, 0.004, 0.0099}) {
    double dh;
    CollisionGoal::Hinge(s, b, &dh);
    const double fd = (CollisionGoal::Hinge(s + 1e-7, b) - CollisionGoal::Hinge(s - 1e-7, b)) / 2e-7;
    EXPECT_NEAR(dh, fd, 1e-6) << s;
  }
}

// Obstacles of every kind, one attached to a link, placed where the arm moves.
std::vector<CollisionObstacle> SomeObstacles(const Skeleton& sk, const std::string& attach_to) {
  std::vector<CollisionObstacle> obs(4);
  obs[0].name = "ball";
  obs[0].shape = Shape::Sphere(0.12);
  obs[0].X_PS.translation() = Eigen::Vector3d(0.4, 0.1, 0.5);
  obs[1].name = "crate";
  obs[1].shape = Shape::Box(Eigen::Vector3d(0.3, 0.2, 0.4));
  obs[1].X_PS.translation() = Eigen::Vector3d(0.3, -0.3, 0.3);
  obs[1].X_PS.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).matrix();
  obs[2].name = "floor";
  obs[2].shape = Shape::HalfSpace();
  obs[2].X_PS.translation() = Eigen::Vector3d(0, 0, 0.25);
  obs[3].name = "tool";
  obs[3].shape = Shape::Capsule(0.03, 0.2);
  obs[3].link = sk.GetFrame(attach_to);
  obs[3].X_PS.translation() = Eigen::Vector3d(0, 0, 0.1);
  return obs;
}

void CheckGradients(const std::string& model, const std::string& attach_to, double tol) {
  const Loaded l = Load(model);
  CollisionGoalOptions o;
  o.margin = 0.1;
  o.smoothing = 0.05;
  o.obstacles = SomeObstacles(*l.skeleton, attach_to);
  const CollisionGoal goal(*l.skeleton, l.setup.model, l.setup.allowed, o);
  std::mt19937_64 rng(42);
  int active_entries = 0;
  double worst = 0.0;
  GradientCheckOptions gc;
  gc.step = 1e-6;
  for (int trial = 0; trial < 40; ++trial) {
    const Eigen::VectorXd q = testing::RandomConfiguration(*l.skeleton, rng);
    const GradientCheckResult res = CheckObjectiveJacobian(goal, *l.skeleton, q, gc);
    ASSERT_TRUE(res.problem.empty()) << res.problem;
    worst = std::max(worst, res.max_relative_error);
    for (int i = 0; i < res.residual.size(); ++i) {
      if (res.residual[i] > 0.0 && res.analytic.row(i).norm() > 1e-3) ++active_entries;
    }
  }
  EXPECT_GT(active_entries, 100) << "too few active pairs for the check to mean anything";
  EXPECT_LE(worst, tol);
  ::testing::Test::RecordProperty("max_relative_error", std::to_string(worst));
  std::printf("%s: max relative Jacobian error %.3g over %d active entries\n", model.c_str(), worst, active_entries);
}

TEST(CollisionGoal, JacobianMatchesCentralDifferencesOnPandaHulls) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf", "panda/meshes/collision/link0.stl");
  CheckGradients("panda/panda.urdf", "panda_hand", 1e-5);
}

TEST(CollisionGoal, JacobianMatchesCentralDifferencesOnIiwa14Primitives) {
  IKOPT_SKIP_WITHOUT_MODELS("iiwa14/iiwa14_primitive_collision.urdf",
                            "iiwa14/meshes/iiwa14/collision/link_7.obj");
  CheckGradients("iiwa14/iiwa14_primitive_collision.urdf", "iiwa_link_7", 1e-4);
}

TEST(CollisionGoal, BroadPhaseNeverDropsAnActivePairAndErrorIsTheMarginViolation) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf", "panda/meshes/collision/link0.stl");
  const Loaded l = Load("panda/panda.urdf");
  CollisionGoalOptions o;
  o.margin = 0.05;
  o.smoothing = 0.02;
  o.obstacles = SomeObstacles(*l.skeleton, "panda_hand");
  const CollisionGoal goal(*l.skeleton, l.setup.model, l.setup.allowed, o);
  std::mt19937_64 rng(8);
  Kinematics kin(*l.skeleton);
  int broad_phase_cuts = 0, violated = 0;
  for (int trial = 0; trial < 100; ++trial) {
    kin.Update(testing::RandomConfiguration(*l.skeleton, rng));
    Eigen::VectorXd r(goal.num_residuals());
    goal.Evaluate(kin, r, nullptr);
    double worst = 0.0;
    for (int i = 0; i < goal.num_residuals(); ++i) {
      const double d = goal.PairDistance(kin, i).distance;
      EXPECT_NEAR(r[i], CollisionGoal::Hinge(o.margin - d, o.smoothing), 1e-12) << goal.PairName(i);
      broad_phase_cuts += d > o.margin + o.smoothing;
      worst = std::max(worst, o.margin - d);
    }
    EXPECT_NEAR(goal.ErrorOf(r).position, std::max(0.0, worst), 1e-9);
    violated += worst > 0.0;
    const CollisionSummary s = goal.Closest(kin);
    EXPECT_NEAR(s.distance, o.margin - worst, 1e-12);
    EXPECT_FALSE(s.a.empty());
  }
  EXPECT_GT(broad_phase_cuts, 0);
  EXPECT_GT(violated, 0);
}

TEST(CollisionGoal, ConstructorErrorsNameTheField) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf", "panda/meshes/collision/link0.stl");
  const Loaded l = Load("panda/panda.urdf");
  auto expect_throw = [&](CollisionGoalOptions o, const std::string& field) {
    try {
      CollisionGoal g(*l.skeleton, l.setup.model, l.setup.allowed, o);
      ADD_FAILURE() << "no throw for " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  CollisionGoalOptions o;
  o.margin = -0.1;
  expect_throw(o, "collision.margin");
  o = {};
  o.smoothing = 0.0;
  expect_throw(o, "collision.smoothing");
  o = {};
  o.ignore_pairs = {{"panda_link1", "no_such_link"}};
  expect_throw(o, "collision.ignore_pairs[0]");
  o = {};
  o.obstacles.resize(1);
  o.obstacles[0].shape = Shape::HalfSpace();
  o.obstacles[0].link = l.skeleton->GetFrame("panda_hand");
  expect_throw(o, "collision.obstacles[0]");
  o = {};
  o.obstacles.resize(1);
  o.obstacles[0].shape = Shape::Sphere(0.1);
  o.obstacles[0].X_PS.translation().x() = std::nan("");
  expect_throw(o, "collision.obstacles[0].pose");
}

// ---- goal file ------------------------------------------------------------------------------

GoalFileOptions FileOptions(const Loaded& l) {
  GoalFileOptions f;
  f.collision_model = l.setup.model;
  f.allowed = l.setup.allowed;
  return f;
}

TEST(CollisionGoalFile, ParsesTheIssueExample) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf", "panda/meshes/collision/link0.stl");
  const Loaded l = Load("panda/panda.urdf");
  const std::string text = R"({"goals": [
    {"type": "collision", "name": "clear", "self": true, "margin": 0.01,
     "obstacles": [
       {"shape": "sphere", "radius": 0.1, "position": [0.5, 0, 0.5]},
       {"shape": "box", "size": [0.4, 0.6, 0.02],
        "pose": {"position": [0.5, 0, 0.2], "quaternion_xyzw": [0, 0, 0, 1]}},
       {"shape": "capsule", "radius": 0.03, "length": 0.2, "link": "panda_hand",
        "pose": {"position": [0, 0, 0.1]}},
       {"shape": "half_space", "normal": [0, 0, 1], "offset": -0.01},
       {"shape": "mesh", "file": ")" + ModelPath("panda/meshes/collision/link0.stl") +
                           R"(", "scale": [1, 1, 1], "pose": {"position": [1.5, 0, 0]}}],
     "ignore_pairs": [["panda_link1", "panda_link3"]]}]})";
  const auto f = ParseGoalFile(text, "clear.json", l.skeleton, FileOptions(l));
  ASSERT_TRUE(f.ok()) << f.error();
  const auto& terms = f->problem.terms();
  ASSERT_EQ(terms.size(), 1u);
  EXPECT_EQ(terms[0].name, "clear");
  const auto* goal = dynamic_cast<const CollisionGoal*>(terms[0].objective.get());
  ASSERT_NE(goal, nullptr);
  EXPECT_EQ(goal->options().obstacles.size(), 5u);
  EXPECT_EQ(goal->options().obstacles[4].shape.type(), ShapeType::kConvex);
  for (int i = 0; i < goal->num_residuals(); ++i) {
    EXPECT_NE(goal->PairName(i), "panda_link1 / panda_link3");
  }
  // "hard": a constraint per pair; without "tolerance" it is b/4 (exactly d >= margin), with it
  // the value given.
  for (const auto& [extra, tolerance] : {std::pair<std::string, double>{"", 0.25 * 0.004},
                                         std::pair<std::string, double>{", \"tolerance\": 1e-7", 1e-7}}) {
    const auto h = ParseGoalFile(R"({"goals": [{"type": "collision", "hard": true, "margin": 0.02,
        "smoothing": 0.004)" + extra + "}]}",
                                 "hard.json", l.skeleton, FileOptions(l));
    ASSERT_TRUE(h.ok()) << h.error();
    ASSERT_EQ(h->problem.terms().size(), 1u);
    EXPECT_TRUE(h->problem.terms()[0].hard);
    EXPECT_EQ(h->problem.terms()[0].hard_tolerance, tolerance);
  }
}

TEST(CollisionGoalFile, BadInputIsAOneLineErrorNamingTheField) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf", "panda/meshes/collision/link0.stl");
  const Loaded l = Load("panda/panda.urdf");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"({"shape": "box", "size": [0.4, 0, 0.02]})", "obstacles[0].size[1]"},
      {R"({"shape": "sphere", "radius": 0.1, "position": [0, 1e999, 0]})", "clear.json"},
      {R"({"shape": "sphere", "radius": 0.1, "colour": "red"})", "colour"},
      {R"({"shape": "cone", "radius": 0.1})", "obstacles[0].shape"},
      {R"({"shape": "sphere", "radius": 0.1, "link": "nowhere"})", "obstacles[0].link"},
      {R"({"shape": "half_space", "normal": [0, 0, 0]})", "obstacles[0].normal"},
      {R"({"shape": "mesh", "file": "no_such_table.stl"})", "no_such_table.stl"},
  };
  for (const auto& [obstacle, field] : cases) {
    const std::string text =
        R"({"goals": [{"type": "collision", "obstacles": [)" + obstacle + "]}]}";
    const auto f = ParseGoalFile(text, "clear.json", l.skeleton, FileOptions(l));
    ASSERT_FALSE(f.ok()) << obstacle;
    EXPECT_NE(f.error().find(field), std::string::npos) << f.error();
    EXPECT_NE(f.error().find("clear.json"), std::string::npos) << f.error();
    EXPECT_EQ(f.error().find('\n'), std::string::npos) << f.error();
  }
  const auto unknown_pair = ParseGoalFile(
      R"({"goals": [{"type": "collision", "ignore_pairs": [["panda_link1", "panda_lnk3"]]}]})",
      "clear.json", l.skeleton, FileOptions(l));
  ASSERT_FALSE(unknown_pair.ok());
  EXPECT_NE(unknown_pair.error().find("ignore_pairs[0][1]"), std::string::npos)
      << unknown_pair.error();
  const auto bad_key = ParseGoalFile(R"({"goals": [{"type": "collision", "marign": 0.1}]})",
                                     "clear.json", l.skeleton, FileOptions(l));
  ASSERT_FALSE(bad_key.ok());
  EXPECT_NE(bad_key.error().find("marign"), std::string::npos) << bad_key.error();
  // Without collision geometry loaded, a collision goal is an error, not a silent no-op.
  const auto none = ParseGoalFile(R"({"goals": [{"type": "collision"}]})", "clear.json",
                                  l.skeleton);
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.error().find("collision geometry"), std::string::npos) << none.error();
}

// ---- the demo: a table under the Panda ------------------------------------------------------

// FCL mesh models of the original (non-convexified) collision meshes of every link, read by the
// collision protocol's judge (bench/fcl_collision_check.h).
struct MeshLink {
  std::string link;
  FrameId frame;
  Eigen::Isometry3d X_LS;
  std::shared_ptr<fcl::CollisionGeometryd> mesh;
};

std::vector<MeshLink> OriginalMeshes(const CollisionModel& model) {
  std::vector<MeshLink> out;
  for (const auto& g : model.links()) {
    for (const auto& s : g.shapes) {
      if (s.shape.type() != ShapeType::kConvex) continue;
      auto mesh = bench::FclMeshFromFile(s.source);
      if (!mesh.ok()) throw std::runtime_error(mesh.error());
      out.push_back({g.link, g.frame, s.X_LS, std::move(mesh).value()});
    }
  }
  return out;
}

TEST(CollisionGoal, TableDemoClearWithTheGoalAndThroughWithout) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf", "panda/meshes/collision/link0.stl");
  const Loaded l = Load("panda/panda.urdf");
  const Skeleton& sk = *l.skeleton;
  // The table: top at z = 0.2 m, in front of the robot.
  CollisionObstacle table;
  table.name = "table";
  const Eigen::Vector3d size(0.6, 1.0, 0.2);
  table.shape = Shape::Box(size);
  table.X_PS.translation() = Eigen::Vector3d(0.6, 0.0, 0.1);
  // The flange (panda_link8) 8 cm above the table top: pointing down, the hand hangs ~0.1 m
  // below the flange and goes through the table.
  const Eigen::Vector3d target(0.55, 0.0, 0.28);
  const double margin = 0.01;
  enum class Form { kNone, kSoft, kHard };
  auto solve = [&](bool with_collision, Form form = Form::kSoft) {
    Problem p(l.skeleton);
    p.AddGoal(std::make_shared<PositionGoal>(sk, sk.GetFrame("panda_link8"), target), 1.0,
              "reach");
    if (with_collision && form != Form::kNone) {
      CollisionGoalOptions o;
      o.margin = margin;
      o.self = true;
      o.obstacles = {table};
      auto goal = std::make_shared<CollisionGoal>(sk, l.setup.model, l.setup.allowed, o);
      if (form == Form::kHard) {
        p.AddHardGoal(goal, goal->ExactMarginTolerance(), "clear");
      } else {
        p.AddGoal(goal, 1.0, "clear");
      }
    }
    return MakeSolver("default")->Solve(p, SolverOptions());
  };
  const auto meshes = OriginalMeshes(*l.setup.model);
  ASSERT_EQ(meshes.size(), 9u);
  fcl::CollisionObjectd table_obj(std::make_shared<fcl::Boxd>(size), table.X_PS);
  auto mesh_distance = [&](const Eigen::VectorXd& q, std::string* closest) {
    Kinematics kin(sk);
    kin.Update(q);
    double best = std::numeric_limits<double>::infinity();
    for (const auto& m : meshes) {
      fcl::CollisionObjectd obj(m.mesh, Eigen::Isometry3d(kin.FramePose(m.frame) * m.X_LS));
      fcl::CollisionRequestd creq;
      fcl::CollisionResultd cres;
      if (fcl::collide(&obj, &table_obj, creq, cres) > 0) {
        *closest = m.link;
        return -1.0;  // penetrating: report a negative distance
      }
      fcl::DistanceRequestd dreq;
      fcl::DistanceResultd dres;
      fcl::distance(&obj, &table_obj, dreq, dres);
      if (dres.min_distance < best) {
        best = dres.min_distance;
        *closest = m.link;
      }
    }
    return best;
  };
  const SolveResult without = solve(false);
  ASSERT_TRUE(without.converged()) << without.message;
  std::string link;
  const double d_without = mesh_distance(without.q, &link);
  EXPECT_LT(d_without, 0.0) << "expected a link through the table without the goal";
  std::printf("table demo: without the goal, %s is through the table\n", link.c_str());
  const SolveResult with = solve(true);
  ASSERT_TRUE(with.converged()) << with.message;
  const double d_with = mesh_distance(with.q, &link);
  EXPECT_GE(d_with, margin - 1e-5) << "closest link " << link;
  // The position target is met in both.
  Kinematics kin(sk);
  kin.Update(with.q);
  EXPECT_LT((kin.FramePosition(sk.GetFrame("panda_link8")) - target).norm(), 1e-5);
  RecordProperty("mesh_distance_with_goal_m", std::to_string(d_with));
  // SolveResult::collision: the goal's closest pair at the answer, with consistent witnesses;
  // the pose file carries it; a problem without a collision goal has none.
  EXPECT_FALSE(without.collision.has_value());
  ASSERT_TRUE(with.collision.has_value());
  const CollisionReport& c = *with.collision;
  EXPECT_EQ(c.term, "clear");
  EXPECT_EQ(c.margin, margin);
  CollisionGoalOptions co;
  co.margin = margin;
  co.obstacles = {table};
  EXPECT_EQ(c.num_pairs, CollisionGoal(sk, l.setup.model, l.setup.allowed, co).num_residuals());
  EXPECT_GE(c.distance, margin - 1e-5);
  EXPECT_NEAR((c.p_WB - c.p_WA).norm(), c.distance, 1e-9);
  if (c.b == "table") {
    EXPECT_LT(c.distance, d_with + 1e-9) << "hull distance exceeds the mesh distance";
    EXPECT_NEAR(c.p_WB.z(), 0.2, 1e-9) << "witness on the table top";
  }
  std::printf("table demo: SolveResult::collision %s / %s at %.5f m\n", c.a.c_str(), c.b.c_str(),
              c.distance);
  const std::string pose = SolvedPoseJson(sk, with, "default");
  EXPECT_NE(pose.find("\"collision\": {\n    \"term\": \"clear\",\n    \"a\": \"" + c.a +
                      "\",\n    \"b\": \"" + c.b + "\""),
            std::string::npos)
      << pose;
  EXPECT_EQ(SolvedPoseJson(sk, without, "default").find("\"collision\""), std::string::npos);
  std::printf("table demo: without the goal %s penetrates; with it the closest link (%s) is "
              "%.4f m from the table (FCL, original meshes); %d vs %d iterations\n",
              "a link", link.c_str(), d_with, without.iterations, with.iterations);
  // The hard form (a constraint per pair, |r| <= b/4, i.e. d >= margin; the default solver
  // runs NLopt SLSQP for it): also clear by the margin, on the hulls and on the meshes.
  const SolveResult hard = solve(true, Form::kHard);
  ASSERT_TRUE(hard.converged()) << hard.message;
  ASSERT_TRUE(hard.collision.has_value());
  EXPECT_GE(hard.collision->distance, margin - 1e-6);
  EXPECT_GE(mesh_distance(hard.q, &link), margin - 1e-6) << "closest link " << link;
  kin.Update(hard.q);
  EXPECT_LT((kin.FramePosition(sk.GetFrame("panda_link8")) - target).norm(), 1e-5);
}

}  // namespace
}  // namespace ikopt

namespace ikopt {
namespace {

// Closest() skips pairs by their bounding spheres: it must equal the full scan exactly.
TEST(CollisionGoal, ClosestEqualsTheFullScan) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf", "panda/meshes/collision/link0.stl");
  const Loaded l = Load("panda/panda.urdf");
  const Skeleton& sk = *l.skeleton;
  CollisionGoalOptions o;
  CollisionObstacle ball;
  ball.name = "ball";
  ball.shape = Shape::Sphere(0.1);
  ball.X_PS.translation() = Eigen::Vector3d(0.4, 0.2, 0.5);
  o.obstacles = {ball};
  const CollisionGoal goal(sk, l.setup.model, l.setup.allowed, o);
  std::mt19937_64 rng(7);
  Kinematics kin(sk);
  for (int t = 0; t < 50; ++t) {
    Eigen::VectorXd q(sk.num_dofs());
    for (int i = 0; i < q.size(); ++i) {
      const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
      q[i] = sk.lower_limits()[i] + u * (sk.upper_limits()[i] - sk.lower_limits()[i]);
    }
    kin.Update(q);
    int best = -1;
    double d_best = 0.0;
    for (int i = 0; i < goal.num_residuals(); ++i) {
      const double d = goal.PairDistance(kin, i).distance;
      if (best < 0 || d < d_best) {
        best = i;
        d_best = d;
      }
    }
    const CollisionSummary s = goal.Closest(kin);
    ASSERT_EQ(s.pair, best) << "trial " << t;
    EXPECT_EQ(s.distance, d_best);
    const DistanceResult d = goal.PairDistance(kin, best);
    EXPECT_EQ(s.p_WA, d.p_WA);
    EXPECT_EQ(s.p_WB, d.p_WB);
    EXPECT_EQ(goal.PairName(best), s.a + " / " + s.b);
  }
}

// SolveResult::collision sums the pairs of every collision goal, whichever goal reports the
// closest pair and in either term order.
TEST(CollisionGoal, SolveReportCountsThePairsOfEveryCollisionGoal) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf", "panda/meshes/collision/link0.stl");
  const Loaded l = Load("panda/panda.urdf");
  const Skeleton& sk = *l.skeleton;
  CollisionGoalOptions self_only;  // self pairs only
  CollisionObstacle far_ball;
  far_ball.name = "far_ball";
  far_ball.shape = Shape::Sphere(0.05);
  far_ball.X_PS.translation() = Eigen::Vector3d(5.0, 0.0, 0.0);  // metres away from everything
  CollisionGoalOptions obstacle_only;
  obstacle_only.self = false;
  obstacle_only.obstacles = {far_ball};
  const auto self_goal =
      std::make_shared<CollisionGoal>(sk, l.setup.model, l.setup.allowed, self_only);
  const auto ball_goal =
      std::make_shared<CollisionGoal>(sk, l.setup.model, l.setup.allowed, obstacle_only);
  const int total = self_goal->num_residuals() + ball_goal->num_residuals();
  ASSERT_GT(self_goal->num_residuals(), 0);
  ASSERT_GT(ball_goal->num_residuals(), 0);
  for (bool ball_first : {true, false}) {
    Problem p(l.skeleton);
    p.AddGoal(std::make_shared<PositionGoal>(sk, sk.GetFrame("panda_link8"),
                                             Eigen::Vector3d(0.4, 0.1, 0.5)),
              1.0, "reach");
    if (ball_first) p.AddGoal(ball_goal, 1.0, "ball");
    p.AddGoal(self_goal, 1.0, "self");
    if (!ball_first) p.AddGoal(ball_goal, 1.0, "ball");
    const SolveResult r = MakeSolver("default")->Solve(p, SolverOptions());
    ASSERT_TRUE(r.collision.has_value()) << "ball_first " << ball_first;
    EXPECT_EQ(r.collision->num_pairs, total) << "ball_first " << ball_first;
    EXPECT_EQ(r.collision->term, "self") << "the self pairs are closer than a ball 5 m away";
    EXPECT_LT(r.collision->distance, 1.0);
  }
}

}  // namespace
}  // namespace ikopt
