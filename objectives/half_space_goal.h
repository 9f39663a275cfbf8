// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// HalfSpaceGoal: a point Q fixed in frame F (p_FQ) stays in the world half-space
// {x : n̂·x ≤ c}; n̂ is the OUTWARD normal of the allowed region (as for the edges of a
// support polygon). One-sided:
//   s = n̂·p_WQ(θ) − c,   r = max(0, s) ∈ R¹ (m),   J = n̂ᵀ ∂p_WQ/∂θ if s > 0, else 0.
// Zero on the allowed side, growing linearly (potential quadratically, so P is C¹) outside.
// Documented kink at s = 0 (the residual is continuous, its derivative jumps).
// Examples: stay above a table top at height h: n = −z, c = −h; stay below a ceiling at height
// h: n = +z, c = h; keep a hand in front of a wall x = 0.5 facing −x: n = +x, c = 0.5.
// ErrorOf: position = |r| (m), the penetration depth.
//
// Thread-safety: immutable; Evaluate may run concurrently with distinct Kinematics.
#pragma once

#include "objectives/frame_goal.h"
#include "objectives/plane_goal.h"

namespace ikopt {

class HalfSpaceGoal final : public FrameGoal {
 public:
  /// Throws std::invalid_argument naming the field ("half_space.frame", "half_space.normal",
  /// "half_space.offset", "half_space.point") on an unknown frame, zero-length normal, NaN/Inf.
  HalfSpaceGoal(const Skeleton& skeleton, FrameId frame, const Eigen::Vector3d& n_W, double offset,
                const Eigen::Vector3d& p_FQ = Eigen::Vector3d::Zero());

  std::string type() const override { return "half_space"; }
  int num_residuals() const override { return 1; }
  void Evaluate(const Kinematics& kin, Eigen::Ref<Eigen::VectorXd> r,
                Eigen::Ref<Eigen::MatrixXd>* J) const override;
  GoalError ErrorOf(const Eigen::Ref<const Eigen::VectorXd>& r) const override;

 private:
  FramePointPlane plane_;
};

}  // namespace ikopt
