// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "objectives/plane_goal.h"

#include <cmath>

#include "objectives/check.h"
#include "objectives/jacobian_ops.h"

namespace ikopt {

FramePointPlane::FramePointPlane(const Eigen::Vector3d& n_W_in, double offset,
                                 const Eigen::Vector3d& p_FQ_in, const std::string& type)
    : n_W(check::UnitVector(n_W_in, type + ".normal")), c(offset), p_FQ(p_FQ_in) {
  check::Finite(offset, type + ".offset");
  check::Finite(p_FQ_in, type + ".point");
}

double FramePointPlane::SignedDistance(const Kinematics& kin, FrameId frame,
                                       Eigen::Vector3d* p_WQ) const {
  *p_WQ = kin.PointPosition(frame, p_FQ);
  return n_W.dot(*p_WQ) - c;
}

PlaneGoal::PlaneGoal(const Skeleton& skeleton, FrameId frame, const Eigen::Vector3d& n_W,
                     double offset, const Eigen::Vector3d& p_FQ)
    : FrameGoal(skeleton, frame, "plane.frame"), plane_(n_W, offset, p_FQ, "plane") {}

void PlaneGoal::Evaluate(const Kinematics& kin, Eigen::Ref<Eigen::VectorXd> r,
                         Eigen::Ref<Eigen::MatrixXd>* J) const {
  Eigen::Vector3d p_WQ;
  r[0] = plane_.SignedDistance(kin, frame(), &p_WQ);
  if (J) AddProjectedPointJacobian(kin, frame(), p_WQ, plane_.n_W, J->row(0));
}

GoalError PlaneGoal::ErrorOf(const Eigen::Ref<const Eigen::VectorXd>& r) const {
  GoalError e;
  e.position = r.cwiseAbs().sum();
  return e;
}

}  // namespace ikopt
