// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "objectives/direction_goal.h"

#include <algorithm>
#include <cmath>

#include "objectives/check.h"

namespace ikopt {

DirectionGoal::DirectionGoal(const Skeleton& skeleton, FrameId frame, const Eigen::Vector3d& axis_F,
                             const Eigen::Vector3d& d_W)
    : FrameGoal(skeleton, frame, "direction.frame") {
  a_F_ = check::UnitVector(axis_F, "direction.axis");
  d_W_ = check::UnitVector(d_W, "direction.direction");
}

void DirectionGoal::Evaluate(const Kinematics& kin, Eigen::Ref<Eigen::VectorXd> r,
                             Eigen::Ref<Eigen::MatrixXd>* J) const {
  const Eigen::Vector3d a_W = kin.FrameRotation(frame()) * a_F_;
  r = a_W - d_W_;
  if (J) kin.AddDirectionJacobian(frame(), a_W, *J);
}

GoalError DirectionGoal::ErrorOf(const Eigen::Ref<const Eigen::VectorXd>& r) const {
  GoalError e;
  e.rotation = 2.0 * std::asin(std::min(1.0, 0.5 * r.norm()));
  return e;
}

}  // namespace ikopt
