// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// PlaneGoal: a point Q fixed in frame F (p_FQ) lies on the world plane {x : n̂·x = c}.
//   r = n̂·p_WQ(θ) − c ∈ R¹ (m): the signed distance of Q from the plane (positive on the side
//   n̂ points to).  J = n̂ᵀ ∂p_WQ/∂θ.
// n̂ = n/|n| (W); c is the signed distance of the plane from the world origin along n̂ (m).
// Smooth everywhere. Use: a pen tip on a table, a foot on the ground, a palm on a wall.
// ErrorOf: position = |r| (m).
//
// Thread-safety: immutable; Evaluate may run concurrently with distinct Kinematics.
#pragma once

#include "objectives/frame_goal.h"

namespace ikopt {

/// What PlaneGoal and HalfSpaceGoal share: the world plane {x : n̂·x = c} (n̂ unit, in W; c in
/// m) and the point Q fixed in the goal's frame F (p_FQ, m, in F).
struct FramePointPlane {
  /// n̂ = n_W / |n_W|. Throws std::invalid_argument naming the field ("<type>.normal",
  /// "<type>.offset", "<type>.point") on a zero-length normal or NaN/Inf.
  FramePointPlane(const Eigen::Vector3d& n_W, double offset, const Eigen::Vector3d& p_FQ,
                  const std::string& type);
  /// s = n̂·p_WQ(θ) − c (m), the signed distance of Q from the plane (positive on the side n̂
  /// points to); p_WQ receives Q's world position (m). Precondition: kin was Update()d.
  double SignedDistance(const Kinematics& kin, FrameId frame, Eigen::Vector3d* p_WQ) const;

  Eigen::Vector3d n_W;   ///< n̂, unit, in W
  double c;              ///< m
  Eigen::Vector3d p_FQ;  ///< m, in F
};

class PlaneGoal final : public FrameGoal {
 public:
  /// Throws std::invalid_argument naming the field ("plane.frame", "plane.normal",
  /// "plane.offset", "plane.point") on an unknown frame, a zero-length normal or NaN/Inf.
  PlaneGoal(const Skeleton& skeleton, FrameId frame, const Eigen::Vector3d& n_W, double offset,
            const Eigen::Vector3d& p_FQ = Eigen::Vector3d::Zero());

  std::string type() const override { return "plane"; }
  int num_residuals() const override { return 1; }
  void Evaluate(const Kinematics& kin, Eigen::Ref<Eigen::VectorXd> r,
                Eigen::Ref<Eigen::MatrixXd>* J) const override;
  bool residual_independent_of_jacobian() const override { return true; }
  GoalError ErrorOf(const Eigen::Ref<const Eigen::VectorXd>& r) const override;

  const Eigen::Vector3d& normal() const { return plane_.n_W; }
  double offset() const { return plane_.c; }

 private:
  FramePointPlane plane_;
};

}  // namespace ikopt
