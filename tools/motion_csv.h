// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Reads a robot motion CSV (what `ikopt retarget --out` writes; docs/viewer.md):
//   frame,time,root_x,root_y,root_z,root_qx,root_qy,root_qz,root_qw,<one column per DOF by name>
// one row per frame; m, rad; the root pose is that of the URDF root link in the world (z up).
// Columns may come in any order after the header names them; a DOF without a column keeps its
// value from `base`. Errors name the file, the line and the column.
//
// Thread-safety: reentrant.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "common/expected.h"
#include "skeleton/skeleton.h"

namespace ikopt::cli {

struct RobotMotion {
  std::vector<double> times;            // s
  std::vector<Eigen::Isometry3d> X_WR;  // root pose per frame
  std::vector<Eigen::VectorXd> qs;      // configuration per frame (size num_dofs)
};

Expected<RobotMotion> ReadRobotMotionCsv(const std::string& path, const Skeleton& skeleton,
                                         const Eigen::VectorXd& base);

}  // namespace ikopt::cli
