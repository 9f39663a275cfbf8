// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "objectives/half_space_goal.h"

#include <cmath>

#include "objectives/check.h"
#include "objectives/jacobian_ops.h"

namespace ikopt {

HalfSpaceGoal::HalfSpaceGoal(const Skeleton& skeleton, FrameId frame, const Eigen::Vector3d& n_W,
                             double offset, const Eigen::Vector3d& p_FQ)
    : FrameGoal(skeleton, frame, "half_space.frame"), p_FQ_(p_FQ), c_(offset) {
  n_W_ = check::UnitVector(n_W, "half_space.normal");
  check::Finite(offset, "half_space.offset");
  check::Finite(p_FQ, "half_space.point");
}

void HalfSpaceGoal::Evaluate(const Kinematics& kin, Eigen::Ref<Eigen::VectorXd> r,
                             Eigen::Ref<Eigen::MatrixXd>* J) const {
  const Eigen::Vector3d p_WQ = kin.PointPosition(frame(), p_FQ_);
  const double s = n_W_.dot(p_WQ) - c_;
  r[0] = s > 0.0 ? s : 0.0;
  if (J && s > 0.0) AddProjectedPointJacobian(kin, frame(), p_WQ, n_W_, J->row(0));
}

GoalError HalfSpaceGoal::ErrorOf(const Eigen::Ref<const Eigen::VectorXd>& r) const {
  GoalError e;
  e.position = r.cwiseAbs().sum();
  return e;
}

}  // namespace ikopt
