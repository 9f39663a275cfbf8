// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "objectives/half_space_goal.h"

#include <cmath>

#include "objectives/check.h"
#include "objectives/jacobian_ops.h"

namespace ikopt {

HalfSpaceGoal::HalfSpaceGoal(const Skeleton& skeleton, FrameId frame, const Eigen::Vector3d& n_W,
                             double offset, const Eigen::Vector3d& p_FQ)
    : FrameGoal(skeleton, frame, "half_space.frame"), plane_(n_W, offset, p_FQ, "half_space") {}

void HalfSpaceGoal::Evaluate(const Kinematics& kin, Eigen::Ref<Eigen::VectorXd> r,
                             Eigen::Ref<Eigen::MatrixXd>* J) const {
  Eigen::Vector3d p_WQ;
  const double s = plane_.SignedDistance(kin, frame(), &p_WQ);
  r[0] = s > 0.0 ? s : 0.0;
  if (J && s > 0.0) AddProjectedPointJacobian(kin, frame(), p_WQ, plane_.n_W, J->row(0));
}

GoalError HalfSpaceGoal::ErrorOf(const Eigen::Ref<const Eigen::VectorXd>& r) const {
  GoalError e;
  e.position = r.cwiseAbs().sum();
  return e;
}

}  // namespace ikopt
