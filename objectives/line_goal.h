// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// LineGoal: a point Q fixed in frame F (p_FQ) lies on a world line through the point O with
// direction d (both in W).
//   r = (I − d̂ d̂ᵀ)(p_WQ(θ) − p_WO) ∈ R³ (m): the perpendicular from the line to Q, in W.
//   J = (I − d̂ d̂ᵀ) ∂p_WQ/∂θ (rank ≤ 2: sliding along the line is free).
// Smooth everywhere. Use: a drill tip on its bore axis, a hand on a rail, a pointer on a ray.
// ErrorOf: position = |r| (m), the distance of Q from the line.
//
// Thread-safety: immutable; Evaluate may run concurrently with distinct Kinematics.
#pragma once

#include "objectives/frame_goal.h"

namespace ikopt {

class LineGoal final : public FrameGoal {
 public:
  /// d_W is normalised. Throws std::invalid_argument naming the field ("line.frame",
  /// "line.origin", "line.direction", "line.point") on an unknown frame, a zero-length
  /// direction or NaN/Inf.
  LineGoal(const Skeleton& skeleton, FrameId frame, const Eigen::Vector3d& p_WO,
           const Eigen::Vector3d& d_W, const Eigen::Vector3d& p_FQ = Eigen::Vector3d::Zero());

  std::string type() const override { return "line"; }
  int num_residuals() const override { return 3; }
  void Evaluate(const Kinematics& kin, Eigen::Ref<Eigen::VectorXd> r,
                Eigen::Ref<Eigen::MatrixXd>* J) const override;
  bool residual_independent_of_jacobian() const override { return true; }
  GoalError ErrorOf(const Eigen::Ref<const Eigen::VectorXd>& r) const override;

 private:
  Eigen::Vector3d p_WO_, d_W_, p_FQ_;
  Eigen::Matrix3d P_;  // I − d̂ d̂ᵀ
};

}  // namespace ikopt
