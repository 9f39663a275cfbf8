// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "objectives/line_goal.h"

#include "objectives/check.h"
#include "objectives/jacobian_ops.h"

namespace ikopt {

LineGoal::LineGoal(const Skeleton& skeleton, FrameId frame, const Eigen::Vector3d& p_WO,
                   const Eigen::Vector3d& d_W, const Eigen::Vector3d& p_FQ)
    : FrameGoal(skeleton, frame, "line.frame"), p_WO_(p_WO), p_FQ_(p_FQ) {
  check::Finite(p_WO, "line.origin");
  d_W_ = check::UnitVector(d_W, "line.direction");
  check::Finite(p_FQ, "line.point");
  P_ = Eigen::Matrix3d::Identity() - d_W_ * d_W_.transpose();
}

void LineGoal::Evaluate(const Kinematics& kin, Eigen::Ref<Eigen::VectorXd> r,
                        Eigen::Ref<Eigen::MatrixXd>* J) const {
  const Eigen::Vector3d p_WQ = kin.PointPosition(frame(), p_FQ_);
  r = P_ * (p_WQ - p_WO_);
  if (J) AddTransformedPointJacobian(kin, frame(), p_WQ, P_, *J);
}

GoalError LineGoal::ErrorOf(const Eigen::Ref<const Eigen::VectorXd>& r) const {
  GoalError e;
  e.position = r.norm();
  return e;
}

}  // namespace ikopt
