// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "objectives/position_goal.h"

#include <stdexcept>

#include "objectives/check.h"

namespace ikopt {

void CheckFrame(const Skeleton& skeleton, FrameId frame, const std::string& field) {
  if (frame.value < 0 || frame.value >= skeleton.num_frames()) {
    throw std::invalid_argument(field + ": unknown frame id " + std::to_string(frame.value));
  }
}

PositionGoal::PositionGoal(const Skeleton& skeleton, FrameId frame, const Eigen::Vector3d& p_WT,
                           const Eigen::Vector3d& p_FQ)
    : FrameGoal(skeleton, frame, "position.frame"), p_WT_(p_WT), p_FQ_(p_FQ) {
  check::Finite(p_WT, "position.target");
  check::Finite(p_FQ, "position.point");
}

void PositionGoal::Evaluate(const Kinematics& kin, Eigen::Ref<Eigen::VectorXd> r,
                            Eigen::Ref<Eigen::MatrixXd>* J) const {
  const Eigen::Vector3d p = kin.PointPosition(frame(), p_FQ_);
  r = p - p_WT_;
  if (J) kin.AddPointJacobian(frame(), p, *J);
}

GoalError PositionGoal::ErrorOf(const Eigen::Ref<const Eigen::VectorXd>& r) const {
  GoalError e;
  e.position = r.norm();
  return e;
}

}  // namespace ikopt
