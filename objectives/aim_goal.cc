// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "objectives/aim_goal.h"

#include <algorithm>
#include <cmath>

#include "objectives/check.h"
#include "objectives/jacobian_ops.h"

namespace ikopt {

AimGoal::AimGoal(const Skeleton& skeleton, FrameId frame, const Eigen::Vector3d& axis_F,
                 const Eigen::Vector3d& p_WT, const Eigen::Vector3d& p_FQ)
    : FrameGoal(skeleton, frame, "aim.frame"), p_WT_(p_WT), p_FQ_(p_FQ) {
  a_F_ = check::UnitVector(axis_F, "aim.axis");
  check::Finite(p_WT, "aim.target");
  check::Finite(p_FQ, "aim.point");
}

void AimGoal::Evaluate(const Kinematics& kin, Eigen::Ref<Eigen::VectorXd> r,
                       Eigen::Ref<Eigen::MatrixXd>* J) const {
  const Eigen::Matrix3d R_WF = kin.FrameRotation(frame());
  const Eigen::Vector3d p_WQ = kin.FramePosition(frame()) + R_WF * p_FQ_;
  const Eigen::Vector3d a_W = R_WF * a_F_;
  const Eigen::Vector3d d = p_WT_ - p_WQ;
  const double rho = d.norm();
  const bool far = rho >= kMinDistance;
  const Eigen::Vector3d u = d / (far ? rho : kMinDistance);
  r = a_W - u;
  if (J) {
    kin.AddDirectionJacobian(frame(), a_W, *J);
    const Eigen::Matrix3d P =
        far ? Eigen::Matrix3d((Eigen::Matrix3d::Identity() - u * u.transpose()) / rho)
            : Eigen::Matrix3d(Eigen::Matrix3d::Identity() / kMinDistance);
    AddTransformedPointJacobian(kin, frame(), p_WQ, P, *J);
  }
}

GoalError AimGoal::ErrorOf(const Eigen::Ref<const Eigen::VectorXd>& r) const {
  GoalError e;
  e.rotation = 2.0 * std::asin(std::min(1.0, 0.5 * r.norm()));
  return e;
}

}  // namespace ikopt
