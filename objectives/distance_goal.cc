// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "objectives/distance_goal.h"

#include <cmath>
#include <stdexcept>

#include "objectives/check.h"
#include "objectives/jacobian_ops.h"

namespace ikopt {

DistanceGoal::DistanceGoal(const Skeleton& skeleton, FrameId frame_a, const Eigen::Vector3d& p_AQ,
                           FrameId frame_b, const Eigen::Vector3d& p_BQ, double d_min, double d_max)
    : frame_a_(frame_a), frame_b_(frame_b), p_AQ_(p_AQ), p_BQ_(p_BQ), d_min_(d_min), d_max_(d_max) {
  CheckFrame(skeleton, frame_a, "distance.frame");
  CheckFrame(skeleton, frame_b, "distance.other_frame");
  check::Finite(p_AQ, "distance.point");
  check::Finite(p_BQ, "distance.other_point");
  check::NonNegative(d_min, "distance.min");
  if (std::isnan(d_max)) throw std::invalid_argument("distance.max: NaN");
  if (d_max < d_min) {
    throw std::invalid_argument("distance.max: " + std::to_string(d_max) + " < distance.min " +
                                std::to_string(d_min));
  }
}

void DistanceGoal::Evaluate(const Kinematics& kin, Eigen::Ref<Eigen::VectorXd> r,
                            Eigen::Ref<Eigen::MatrixXd>* J) const {
  const Eigen::Vector3d p_WA = kin.PointPosition(frame_a_, p_AQ_);
  const Eigen::Vector3d p_WB = kin.PointPosition(frame_b_, p_BQ_);
  const Eigen::Vector3d d = p_WA - p_WB;
  const double rho = d.norm();
  double excess = 0.0;
  if (rho > d_max_) {
    excess = rho - d_max_;
  } else if (rho < d_min_) {
    excess = rho - d_min_;
  }
  // Exact-distance goals (d_min == d_max) are active on both sides: r = ρ − d.
  const bool active = excess != 0.0 || d_min_ == d_max_;
  r[0] = excess;
  if (J && active) {
    const Eigen::Vector3d u =
        rho >= kMinDistance ? Eigen::Vector3d(d / rho) : Eigen::Vector3d::UnitX();
    AddProjectedRelativeJacobian(kin, frame_a_, p_WA, frame_b_, p_WB, u, J->row(0));
  }
}

GoalError DistanceGoal::ErrorOf(const Eigen::Ref<const Eigen::VectorXd>& r) const {
  GoalError e;
  e.position = r.cwiseAbs().sum();
  return e;
}

}  // namespace ikopt
