// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "objectives/plane_goal.h"

#include <cmath>

#include "objectives/check.h"
#include "objectives/jacobian_ops.h"

namespace ikopt {

PlaneGoal::PlaneGoal(const Skeleton& skeleton, FrameId frame, const Eigen::Vector3d& n_W,
                     double offset, const Eigen::Vector3d& p_FQ)
    : FrameGoal(skeleton, frame, "plane.frame"), p_FQ_(p_FQ), c_(offset) {
  n_W_ = check::UnitVector(n_W, "plane.normal");
  check::Finite(offset, "plane.offset");
  check::Finite(p_FQ, "plane.point");
}

void PlaneGoal::Evaluate(const Kinematics& kin, Eigen::Ref<Eigen::VectorXd> r,
                         Eigen::Ref<Eigen::MatrixXd>* J) const {
  const Eigen::Vector3d p_WQ = kin.PointPosition(frame(), p_FQ_);
  r[0] = n_W_.dot(p_WQ) - c_;
  if (J) AddProjectedPointJacobian(kin, frame(), p_WQ, n_W_, J->row(0));
}

GoalError PlaneGoal::ErrorOf(const Eigen::Ref<const Eigen::VectorXd>& r) const {
  GoalError e;
  e.position = r.cwiseAbs().sum();
  return e;
}

}  // namespace ikopt
