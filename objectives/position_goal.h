// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// PositionGoal: a point fixed in frame F reaches a world point.
//   r = p_WQ(θ) − p_WT ∈ R³ (m), with p_WQ = X_WF(θ) p_FQ.
//   J = ∂p_WQ/∂θ (the point Jacobian, world-aligned).
// Potential P = |r|² (Zhao–Badler's position goal, ∇P = 2(p − r)). Smooth everywhere.
#pragma once

#include "objectives/frame_goal.h"

namespace ikopt {

class PositionGoal final : public FrameGoal {
 public:
  /// Throws std::invalid_argument naming the field if frame is invalid or any input not finite.
  PositionGoal(const Skeleton& skeleton, FrameId frame, const Eigen::Vector3d& p_WT,
               const Eigen::Vector3d& p_FQ = Eigen::Vector3d::Zero());

  std::string type() const override { return "position"; }
  int num_residuals() const override { return 3; }
  void Evaluate(const Kinematics& kin, Eigen::Ref<Eigen::VectorXd> r,
                Eigen::Ref<Eigen::MatrixXd>* J) const override;
  bool residual_independent_of_jacobian() const override { return true; }
  GoalError ErrorOf(const Eigen::Ref<const Eigen::VectorXd>& r) const override;

  const Eigen::Vector3d& target() const { return p_WT_; }

 private:
  Eigen::Vector3d p_WT_, p_FQ_;
};

}  // namespace ikopt
