// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "render/motion_edit_picture.h"

#include <cmath>
#include <stdexcept>

#include "render/stick_figure.h"

namespace ikopt {

std::vector<int> DefaultAnimationSvgFrames(const AnimationResult& result, int count) {
  return SpreadFrames(result.first_frame, result.last_frame, count);
}

std::string AnimationSvg(const Motion& source, const AnimationResult& result,
                         const std::vector<int>& frames, const Eigen::Vector3d& up,
                         const std::string& title) {
  if (frames.empty()) throw std::invalid_argument("frames: no frame to draw");
  const FigureSkeleton bvh = MakeFigureSkeleton(result.clip);
  const Skeleton& sk = *bvh.skeleton;
  std::vector<StickFigureColumn> columns;
  for (int t : frames) {
    if (t < result.first_frame || t > result.last_frame) {
      throw std::invalid_argument(
          "frames: " + std::to_string(t) + " is outside the edited range [" +
          std::to_string(result.first_frame) + ", " + std::to_string(result.last_frame) + "]");
    }
    const AnimationFrameStats& st = result.frames[t - result.first_frame];
    StickFigureColumn col;
    col.title = "frame " + std::to_string(t) + " (" + st.status + ")";
    StickFigurePose before;
    before.q = bvh.FrameConfiguration(source, t);
    before.css_class = "before";
    before.color = "#999999";
    before.dash = "3 2";
    before.stroke_width = 1.5;
    StickFigurePose after;
    after.q = bvh.FrameConfiguration(result.clip, t);
    after.css_class = "after";
    col.poses = {before, after};
    for (const GoalMarker& m : st.markers) {
      StickFigureMarker mk;
      mk.p_W = m.p_W;
      const bool known = m.goal >= 0 && m.goal < static_cast<int>(result.goal_names.size());
      if (known && result.goal_types[m.goal] == "foot_lock") {
        mk.filled = true;  // locked feet: small dots, no label (they crowd the feet)
        mk.color = "#ff7f0e";
      } else if (known) {
        mk.label = result.goal_names[m.goal];
      }
      col.markers.push_back(mk);
    }
    if (!st.support_polygon.empty()) col.polygons.push_back(st.support_polygon);
    columns.push_back(std::move(col));
  }
  StickFigureOptions opt;
  opt.up_W = up;
  opt.forward_W =
      std::abs(up.normalized().z()) > 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitZ();
  opt.title = title;
  opt.legend = {{"#999999", "source (before)"},
                {"#1f77b4", "edited (after)"},
                {"#ff7f0e", "locked feet"},
                {"#d62728", "goal targets"},
                {"#2ca02c", "support polygon"}};
  return RenderStickFigures(sk, columns, opt);
}

}  // namespace ikopt
