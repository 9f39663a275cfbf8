// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// PoseGoal: frame F (optionally a point/frame offset X_FE in it) reaches the world pose X_WT.
//   r = [ p_WE(θ) − p_WT ;  L · Log(R_WTᵀ R_WE(θ)) ] ∈ R⁶
// The length scale L (m/rad) makes metres and radians commensurate in |r|²: a rotation error
// of 1 rad weighs as a position error of L metres. Default 0.2 m/rad, about a hand's length
// (a point 0.2 m from the frame origin moves 0.2 m per radian); on the 6–7-DOF arms of the
// benchmarks any L in [0.1, 0.3] converged in the fewest iterations (1.0 took ~15% more). Error
// split: position = |r[0:3]| m, rotation = |r[3:6]|/L rad. Jacobian as PositionGoal (top) and
// OrientationGoal (bottom, exact log Jacobian); kink at a half-turn rotation error.
#pragma once

#include "objectives/frame_goal.h"

namespace ikopt {

class PoseGoal final : public FrameGoal {
 public:
  /// Throws std::invalid_argument if frame is invalid, X_WT or X_FE not finite/proper, or
  /// length_scale not > 0.
  PoseGoal(const Skeleton& skeleton, FrameId frame, const Eigen::Isometry3d& X_WT,
           double length_scale = 0.2,
           const Eigen::Isometry3d& X_FE = Eigen::Isometry3d::Identity());

  std::string type() const override { return "pose"; }
  int num_residuals() const override { return 6; }
  void Evaluate(const Kinematics& kin, Eigen::Ref<Eigen::VectorXd> r,
                Eigen::Ref<Eigen::MatrixXd>* J) const override;
  bool residual_independent_of_jacobian() const override { return true; }
  GoalError ErrorOf(const Eigen::Ref<const Eigen::VectorXd>& r) const override;

  const Eigen::Isometry3d& target() const { return X_WT_; }
  double length_scale() const { return L_; }

 private:
  Eigen::Isometry3d X_WT_, X_FE_;
  double L_;
  bool has_offset_;
};

}  // namespace ikopt
