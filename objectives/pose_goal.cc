// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "objectives/pose_goal.h"

#include "objectives/check.h"
#include "objectives/so3.h"

namespace ikopt {

PoseGoal::PoseGoal(const Skeleton& skeleton, FrameId frame, const Eigen::Isometry3d& X_WT,
                   double length_scale, const Eigen::Isometry3d& X_FE)
    : FrameGoal(skeleton, frame, "pose.frame"), X_WT_(X_WT), X_FE_(X_FE), L_(length_scale) {
  check::Finite(X_WT.translation(), "pose.target.position");
  check::Rotation(X_WT.linear(), "pose.target.orientation");
  check::Finite(X_FE.translation(), "pose.offset.position");
  check::Rotation(X_FE.linear(), "pose.offset.orientation");
  check::Positive(length_scale, "pose.length_scale");
  has_offset_ = !X_FE.isApprox(Eigen::Isometry3d::Identity(), 0.0);
}

void PoseGoal::Evaluate(const Kinematics& kin, Eigen::Ref<Eigen::VectorXd> r,
                        Eigen::Ref<Eigen::MatrixXd>* J) const {
  Eigen::Matrix3d R_WE = kin.FrameRotation(frame());
  Eigen::Vector3d p_WE = kin.FramePosition(frame());
  if (has_offset_) {
    p_WE += R_WE * X_FE_.translation();
    R_WE = R_WE * X_FE_.linear();
  }
  const Eigen::Matrix3d R_TE = X_WT_.linear().transpose() * R_WE;
  Eigen::Matrix3d Jr_inv;
  const Eigen::Vector3d phi = J ? so3::LogWithRightJacobianInverse(R_TE, &Jr_inv) : so3::Log(R_TE);
  r.head<3>() = p_WE - X_WT_.translation();
  r.tail<3>() = L_ * phi;
  if (J) {
    // Angular rows L J_r⁻¹ R_WEᵀ ω, applied per joint in the Jacobian's walk (J is zero on
    // entry; a second pass over every column cost ~340 instructions per Panda evaluation).
    const Eigen::Matrix3d M = L_ * Jr_inv * R_WE.transpose();
    kin.AddFrameJacobian(frame(), p_WE, M, *J);
  }
}

GoalError PoseGoal::ErrorOf(const Eigen::Ref<const Eigen::VectorXd>& r) const {
  GoalError e;
  e.position = r.head<3>().norm();
  e.rotation = r.tail<3>().norm() / L_;
  return e;
}

}  // namespace ikopt
