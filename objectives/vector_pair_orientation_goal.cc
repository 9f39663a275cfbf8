// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "objectives/vector_pair_orientation_goal.h"

#include <algorithm>
#include <cmath>

#include "objectives/check.h"
#include "objectives/so3.h"

namespace ikopt {

VectorPairOrientationGoal::VectorPairOrientationGoal(const Skeleton& skeleton, FrameId frame,
                                                     const Eigen::Matrix3d& R_WG)
    : FrameGoal(skeleton, frame, "vector_pair_orientation.frame"), R_WG_(R_WG) {
  check::Rotation(R_WG, "vector_pair_orientation.target");
}

void VectorPairOrientationGoal::Evaluate(const Kinematics& kin, Eigen::Ref<Eigen::VectorXd> r,
                                         Eigen::Ref<Eigen::MatrixXd>* J) const {
  const Eigen::Matrix3d R_WF = kin.FrameRotation(frame());
  const Eigen::Vector3d x_W = R_WF.col(0), y_W = R_WF.col(1);
  r.head<3>() = x_W - R_WG_.col(0);
  r.tail<3>() = y_W - R_WG_.col(1);
  if (J) {
    kin.AddDirectionJacobian(frame(), x_W, J->topRows<3>());
    kin.AddDirectionJacobian(frame(), y_W, J->bottomRows<3>());
  }
}

GoalError VectorPairOrientationGoal::ErrorOf(const Eigen::Ref<const Eigen::VectorXd>& r) const {
  GoalError e;
  const Eigen::Vector3d rx = r.head<3>(), ry = r.tail<3>();
  const Eigen::Vector3d u = R_WG_.col(0) + rx, v = R_WG_.col(1) + ry;
  const double tol = 1e-9;
  if (std::abs(u.norm() - 1.0) < tol && std::abs(v.norm() - 1.0) < tol &&
      std::abs(u.dot(v)) < tol) {
    Eigen::Matrix3d R_WF;
    R_WF << u, v, u.cross(v);
    e.rotation = so3::Log(R_WG_.transpose() * R_WF).norm();
  } else {
    const double s = std::max(rx.norm(), ry.norm()) / std::sqrt(2.0);
    e.rotation = 2.0 * std::asin(std::min(1.0, s));
  }
  return e;
}

}  // namespace ikopt
