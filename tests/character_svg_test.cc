// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Stick-figure SVG renders (render/stick_figure.h, render/solve_picture.h): the right number of bones,
// markers, polygons and guides; well-formed (balanced tags, escaped text); errors name fields.
#include <gtest/gtest.h>

#include <regex>
#include <stdexcept>

#include "render/solve_picture.h"
#include "render/stick_figure.h"
#include "objectives/direction_goal.h"
#include "objectives/position_goal.h"
#include "solver/solver.h"
#include "tests/support/test_support.h"

namespace ikopt {
namespace {

size_t Count(const std::string& s, const std::string& what) {
  size_t n = 0;
  for (size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

// Every element opened is closed (or self-closed), in order: a well-formedness check of the
// document's element structure.
bool Balanced(const std::string& svg) {
  std::vector<std::string> open;
  const std::regex tag("<(/?)([a-zA-Z]+)[^>]*?(/?)>");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), tag); it != std::sregex_iterator();
       ++it) {
    const std::string name = (*it)[2];
    if ((*it)[1] == "/") {
      if (open.empty() || open.back() != name) return false;
      open.pop_back();
    } else if ((*it)[3] != "/") {
      open.push_back(name);
    }
  }
  return open.empty();
}

// world → base (floating) → upper (revolute "shoulder" at the base origin: a zero-length bone,
// not drawn) → lower ("elbow", 0.3 m) → wrist_link ("wrist", 0.25 m) + user frame "tip" 0.1 m
// beyond: three bones.
Skeleton Arm() {
  SkeletonBuilder b("arm");
  b.AddLink("base").AddLink("upper").AddLink("lower").AddLink("wrist_link");
  JointSpec j;
  j.name = "shoulder";
  j.type = JointType::kRevolute;
  j.parent_link = "base";
  j.child_link = "upper";
  j.axis = Eigen::Vector3d::UnitY();
  b.AddJoint(j);
  j.name = "elbow";
  j.parent_link = "upper";
  j.child_link = "lower";
  j.X_PJ.translation() = Eigen::Vector3d(0, 0, 0.3);
  b.AddJoint(j);
  j.name = "wrist";
  j.parent_link = "lower";
  j.child_link = "wrist_link";
  j.X_PJ.translation() = Eigen::Vector3d(0, 0, 0.25);
  b.AddJoint(j);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0, 0, 0.1);
  b.AddFrame("tip", "wrist_link", X);
  b.AddFloatingBase();
  return b.Build();
}

TEST(StickFigureSvg, BonesSkipFloatingJointsAndZeroLengths) {
  const Skeleton sk = Arm();
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(sk.num_dofs());
  const std::vector<StickFigureBone> bones = StickFigureBones(sk, q);
  // shoulder (base → upper) has zero length: no bone; elbow, wrist and the tip frame: 3 bones.
  EXPECT_EQ(bones.size(), 3u);
  for (const StickFigureBone& b : bones) {
    EXPECT_NE(sk.frame(b.from).name, "world");  // the floating joint is not a bone
  }
}

TEST(StickFigureSvg, CountsEverythingItDraws) {
  const Skeleton sk = Arm();
  StickFigureColumn a, b;
  a.title = "a <&> \"b\"";
  StickFigurePose p1, p2;
  p1.q = Eigen::VectorXd::Zero(sk.num_dofs());
  p1.css_class = "before";
  p2.q = p1.q;
  p2.q[sk.GetDof("elbow")] = 1.0;
  a.poses = {p1, p2};
  a.markers = {{Eigen::Vector3d(0.2, 0, 0.4), "target"}, {Eigen::Vector3d(50, 0, 0), "far away"}};
  a.polygons = {{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.1, 0, 0), Eigen::Vector3d(0, 0.1, 0)}};
  a.guides = {{Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 1)}};
  b.poses = {p2};
  StickFigureOptions opt;
  opt.up_W = Eigen::Vector3d::UnitZ();
  opt.forward_W = Eigen::Vector3d::UnitX();
  opt.title = "T & t";
  const std::string svg = RenderStickFigures(sk, {a, b}, opt);
  // 3 bones per pose, 3 poses, 2 views.
  EXPECT_EQ(Count(svg, "class=\"bone "), 3u * 3u * 2u);
  EXPECT_EQ(Count(svg, "class=\"bone before\""), 3u * 2u);
  EXPECT_EQ(Count(svg, "class=\"marker\""), 2u * 2u);
  EXPECT_EQ(Count(svg, "class=\"support\""), 2u);
  EXPECT_EQ(Count(svg, "class=\"guide\""), 2u);
  EXPECT_NE(svg.find("far away (off panel)"), std::string::npos);  // kept inside, labelled
  EXPECT_NE(svg.find("a &lt;&amp;&gt; &quot;b&quot;"), std::string::npos);
  EXPECT_EQ(svg.find("a <&>"), std::string::npos);
  EXPECT_TRUE(Balanced(svg));
  // One view only.
  opt.side_view = false;
  EXPECT_EQ(Count(RenderStickFigures(sk, {a}, opt), "class=\"bone "), 3u * 2u);
}

TEST(StickFigureSvg, BadInputNamesTheField) {
  const Skeleton sk = Arm();
  auto message = [&](const std::vector<StickFigureColumn>& c, const StickFigureOptions& o) {
    try {
      (void)RenderStickFigures(sk, c, o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message({}, {}).find("columns"), std::string::npos);
  StickFigureColumn c;
  StickFigurePose p;
  p.q = Eigen::VectorXd::Zero(2);
  c.poses = {p};
  EXPECT_NE(message({c}, {}).find("columns[0].poses[0].q"), std::string::npos);
  c.poses[0].q = Eigen::VectorXd::Zero(sk.num_dofs());
  StickFigureOptions o;
  o.forward_W = o.up_W;
  EXPECT_NE(message({c}, o).find("forward_W"), std::string::npos);
}

TEST(SolveSvg, PandaSolveWithItsTarget) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  auto sk = std::make_shared<const Skeleton>(testing::LoadModel("panda/panda.urdf"));
  Problem p(sk);
  const Eigen::Vector3d target(0.45, 0.1, 0.4);
  p.AddGoal(std::make_shared<PositionGoal>(*sk, sk->GetFrame("panda_hand_tcp"), target), 1.0,
            "reach");
  p.AddGoal(std::make_shared<DirectionGoal>(*sk, sk->GetFrame("panda_hand_tcp"),
                                            Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitZ()),
            1.0, "down");
  const SolveResult r = MakeSolver("default")->Solve(p, SolverOptions{});
  ASSERT_TRUE(r.converged()) << r.message;
  const std::vector<StickFigureMarker> markers = ProblemMarkers(p);
  ASSERT_EQ(markers.size(), 1u);  // the direction goal has no target point
  EXPECT_EQ(markers[0].label, "reach");
  EXPECT_TRUE(markers[0].p_W.isApprox(target));
  const std::string svg = SolveSvg(p, r, "panda");
  const size_t bones = StickFigureBones(*sk, r.q).size() + StickFigureBones(*sk, p.seed()).size();
  EXPECT_GT(bones, 10u);
  EXPECT_EQ(Count(svg, "class=\"bone "), 2 * bones);
  EXPECT_EQ(Count(svg, "class=\"marker\""), 2u);
  EXPECT_TRUE(Balanced(svg));
}

}  // namespace
}  // namespace ikopt
