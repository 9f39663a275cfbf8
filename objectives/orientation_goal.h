// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// OrientationGoal (log form): frame F reaches the world orientation R_WG.
//   r = Log(R_WGᵀ R_WF(θ)) ∈ R³ (rad), the rotation vector of the error, expressed in G.
//   J = Jr⁻¹(r) R_WFᵀ J_ω, with J_ω the world angular Jacobian of F (so3.h). Exact, not the
//   small-angle approximation, for |r| < π; |r| = π (half-turn error) is the documented kink.
// For Zhao–Badler's orthonormal-vector form see objectives/vector_pair_orientation_goal.h.
#pragma once

#include "objectives/frame_goal.h"

namespace ikopt {

class OrientationGoal final : public FrameGoal {
 public:
  /// Throws std::invalid_argument if frame is invalid or R_WG is not a finite rotation.
  OrientationGoal(const Skeleton& skeleton, FrameId frame, const Eigen::Matrix3d& R_WG);

  std::string type() const override { return "orientation"; }
  int num_residuals() const override { return 3; }
  void Evaluate(const Kinematics& kin, Eigen::Ref<Eigen::VectorXd> r,
                Eigen::Ref<Eigen::MatrixXd>* J) const override;
  bool residual_independent_of_jacobian() const override { return true; }
  GoalError ErrorOf(const Eigen::Ref<const Eigen::VectorXd>& r) const override;

 private:
  Eigen::Matrix3d R_WG_;
};

}  // namespace ikopt
