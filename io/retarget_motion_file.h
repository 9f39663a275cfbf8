// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Robot motion files (`ikopt retarget --out MOTION.csv`, read by `ikopt view --motion`): CSV,
// one header row, one row per frame:
//   frame,time,root_x,root_y,root_z,root_qx,root_qy,root_qz,root_qw,<one column per robot DOF>
// frame = clip frame index, time = frame × frame time (s); root_* the pose of the robot's root
// link in the robot's world (m; unit quaternion, x y z w, sign continuous from frame to frame,
// w ≥ 0 on the first); then every DOF of the robot but the floating base, by DOF name (the
// joint name for one-DOF joints), m or rad. Numbers with 17 significant digits: a file read
// back gives the same doubles. The text depends only on the result's poses, so the same
// retarget writes the same bytes.
//
// Thread-safety: reentrant.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "character/retarget.h"
#include "common/expected.h"
#include "skeleton/skeleton.h"

namespace ikopt {

/// A robot motion file's content.
struct RobotMotion {
  std::vector<std::string> dof_names;  ///< the joint columns, in order
  std::vector<int> frame;
  std::vector<double> time;
  std::vector<Eigen::Vector3d> root_p;
  std::vector<Eigen::Quaterniond> root_q;
  Eigen::MatrixXd joints;  ///< frames × dof_names
  int num_frames() const { return static_cast<int>(frame.size()); }
  /// The configuration of `robot` (loaded with a floating base, as retargeted) at frame row t:
  /// the floating base from root_p/root_q, the joints by name. Throws std::invalid_argument if a
  /// column is not a DOF of the robot or t is out of range.
  Eigen::VectorXd Configuration(const Skeleton& robot, int t) const;
};

/// The CSV text of a retarget result (see the file comment).
std::string RobotMotionCsv(const RetargetResult& result);
/// Parses a robot motion file; errors name the source and line ("walk.csv:7: expected 34
/// fields, got 33"; "walk.csv:1: header: expected frame,time,root_x,..."). Never throws.
Expected<RobotMotion> ParseRobotMotionCsv(const std::string& text, const std::string& source);
Expected<RobotMotion> ReadRobotMotionFile(const std::string& path);

}  // namespace ikopt
