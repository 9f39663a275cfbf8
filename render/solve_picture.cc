// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "render/solve_picture.h"

#include <stdexcept>

#include "objectives/aim_goal.h"
#include "objectives/pose_goal.h"
#include "objectives/position_goal.h"

namespace ikopt {

std::vector<StickFigureMarker> ProblemMarkers(const Problem& problem) {
  std::vector<StickFigureMarker> out;
  for (const Term& t : problem.terms()) {
    const Objective* o = t.objective.get();
    StickFigureMarker m;
    m.label = t.name;
    if (const auto* p = dynamic_cast<const PositionGoal*>(o)) {
      m.p_W = p->target();
    } else if (const auto* p = dynamic_cast<const PoseGoal*>(o)) {
      m.p_W = p->target().translation();
    } else if (const auto* p = dynamic_cast<const AimGoal*>(o)) {
      m.p_W = p->target();
    } else {
      continue;
    }
    out.push_back(m);
  }
  return out;
}

std::string SolveSvg(const Problem& problem, const SolveResult& result, const std::string& title,
                     const Eigen::Vector3d& up_W, const Eigen::Vector3d& forward_W) {
  const Skeleton& sk = problem.skeleton();
  if (result.q.size() != sk.num_dofs()) throw std::invalid_argument("result.q: wrong size");
  StickFigureColumn col;
  col.title = std::string(SolveStatusName(result.status));
  StickFigurePose seed;
  seed.q = problem.seed().size() == sk.num_dofs() ? problem.seed() : sk.MidConfiguration();
  seed.css_class = "before";
  seed.color = "#999999";
  seed.dash = "3 2";
  seed.stroke_width = 1.5;
  StickFigurePose solved;
  solved.q = result.q;
  col.poses = {seed, solved};
  col.markers = ProblemMarkers(problem);
  StickFigureOptions opt;
  opt.up_W = up_W;
  opt.forward_W = forward_W;
  opt.panel_width = 300;
  opt.panel_height = 300;
  opt.title = title;
  opt.legend = {{"#999999", "seed"}, {"#1f77b4", "solved"}, {"#d62728", "targets"}};
  return RenderStickFigures(sk, {col}, opt);
}

}  // namespace ikopt
