// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "objectives/orientation_goal.h"

#include "objectives/check.h"
#include "objectives/so3.h"

namespace ikopt {

OrientationGoal::OrientationGoal(const Skeleton& skeleton, FrameId frame,
                                 const Eigen::Matrix3d& R_WG)
    : FrameGoal(skeleton, frame, "orientation.frame"), R_WG_(R_WG) {
  check::Rotation(R_WG, "orientation.target");
}

void OrientationGoal::Evaluate(const Kinematics& kin, Eigen::Ref<Eigen::VectorXd> r,
                               Eigen::Ref<Eigen::MatrixXd>* J) const {
  const Eigen::Matrix3d R_WF = kin.FrameRotation(frame());
  const Eigen::Matrix3d R_GF = R_WG_.transpose() * R_WF;
  Eigen::Matrix3d Jr_inv;
  const Eigen::Vector3d phi = J ? so3::LogWithRightJacobianInverse(R_GF, &Jr_inv) : so3::Log(R_GF);
  r = phi;
  if (J) {
    kin.AddAngularJacobian(frame(), *J);
    const Eigen::Matrix3d M = Jr_inv * R_WF.transpose();
    // Column by column: no m × n temporary on the heap in the hot path.
    for (Eigen::Index j = 0; j < J->cols(); ++j) {
      const Eigen::Vector3d w = J->col(j);
      J->col(j) = M * w;
    }
  }
}

GoalError OrientationGoal::ErrorOf(const Eigen::Ref<const Eigen::VectorXd>& r) const {
  GoalError e;
  e.rotation = r.norm();
  return e;
}

}  // namespace ikopt
