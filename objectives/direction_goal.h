// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// DirectionGoal: an axis a_F fixed in frame F becomes parallel to (and has the sense of) a
// world direction d; rotation about the axis is free.
//   r = R_WF(θ) â_F − d̂ ∈ R³ (unitless), measured and expressed in W.
//   J = ω × (R_WF â_F) per column, ω the world angular Jacobian of F.
// r = 0 iff the axis has direction d̂; the opposite sense gives |r| = 2 (not a solution).
// Smooth everywhere. Use: keep a tool vertical, a camera's optical axis level, a foot sole
// parallel to the ground (a_F = sole normal, d = up).
//
// ErrorOf (rotation, rad): 2·asin(min(1, |r|/2)), the angle between the axes.
//
// Thread-safety: immutable; Evaluate may run concurrently with distinct Kinematics.
#pragma once

#include "objectives/frame_goal.h"

namespace ikopt {

class DirectionGoal final : public FrameGoal {
 public:
  /// Both vectors are normalised. Throws std::invalid_argument naming the field
  /// ("direction.frame", "direction.axis", "direction.direction") on an unknown frame, a
  /// zero-length vector or NaN/Inf.
  DirectionGoal(const Skeleton& skeleton, FrameId frame, const Eigen::Vector3d& axis_F,
                const Eigen::Vector3d& d_W);

  std::string type() const override { return "direction"; }
  int num_residuals() const override { return 3; }
  void Evaluate(const Kinematics& kin, Eigen::Ref<Eigen::VectorXd> r,
                Eigen::Ref<Eigen::MatrixXd>* J) const override;
  bool residual_independent_of_jacobian() const override { return true; }
  GoalError ErrorOf(const Eigen::Ref<const Eigen::VectorXd>& r) const override;

 private:
  Eigen::Vector3d a_F_, d_W_;
};

}  // namespace ikopt
