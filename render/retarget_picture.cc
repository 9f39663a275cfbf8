// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "render/retarget_picture.h"

#include <stdexcept>

#include "character/figure.h"
#include "render/stick_figure.h"
#include "skeleton/kinematics.h"

namespace ikopt {

std::vector<int> DefaultRetargetSvgFrames(const RetargetResult& result, int count) {
  std::vector<int> frames;
  const int a = result.first_frame, b = result.last_frame;
  if (b < a || count < 1) return frames;
  if (count == 1 || a == b) return {a};
  for (int i = 0; i < count; ++i) {
    const int t = a + static_cast<int>((static_cast<long long>(b - a) * i) / (count - 1));
    if (frames.empty() || frames.back() != t) frames.push_back(t);
  }
  return frames;
}

std::string RetargetSvg(const Motion& source, const RetargetResult& result,
                        const std::vector<int>& frames, const std::string& title, double gap) {
  if (frames.empty()) throw std::invalid_argument("frames: no frame to draw");
  const FigureSkeleton fig = MakeFigureSkeleton(source);
  const Skeleton& fs = *fig.skeleton;
  Kinematics fk(fs);
  const Skeleton& robot = *result.robot;
  Kinematics rk(robot);
  std::vector<StickFigureColumn> columns;
  for (int t : frames) {
    if (t < result.first_frame || t > result.last_frame) {
      throw std::invalid_argument(
          "frames: " + std::to_string(t) + " is outside the retargeted range [" +
          std::to_string(result.first_frame) + ", " + std::to_string(result.last_frame) + "]");
    }
    const int i = t - result.first_frame;
    const RetargetFrameStats& st = result.frames[i];
    StickFigureColumn col;
    col.title = "frame " + std::to_string(t) + " (" + st.status + ")";
    const Eigen::VectorXd q_src = fig.FrameConfiguration(source, t);
    fk.Update(q_src);
    rk.Update(result.q[i]);
    // Beside the robot: shifted to the robot's right (−y) by `gap`, about the robot's root.
    const Eigen::Vector3d shift(0.0, -gap, 0.0);
    StickFigureSegments src;
    src.css_class = "source";
    src.color = "#7f7f7f";
    src.dash = "4 2";
    for (const StickFigureBone& b : StickFigureBones(fs, q_src)) {
      src.segments.emplace_back(result.ToRobotWorld(fk.FramePosition(b.from)) + shift,
                                result.ToRobotWorld(fk.FramePosition(b.to)) + shift);
    }
    col.figures.push_back(std::move(src));
    StickFigurePose robot_pose;
    robot_pose.q = result.q[i];
    robot_pose.css_class = "robot";
    robot_pose.color = "#1f77b4";
    col.poses.push_back(std::move(robot_pose));
    for (const Eigen::Vector3d& p : st.locks) {
      StickFigureMarker m;
      m.p_W = p;
      m.filled = true;
      col.markers.push_back(m);
    }
    columns.push_back(std::move(col));
  }
  StickFigureOptions opt;
  opt.up_W = Eigen::Vector3d::UnitZ();
  opt.forward_W = Eigen::Vector3d::UnitX();
  opt.title = title;
  opt.legend = {{"#7f7f7f", "source (clip, scaled into the robot's world)"}, {"#1f77b4", "robot"}};
  return RenderStickFigures(robot, columns, opt);
}

}  // namespace ikopt
