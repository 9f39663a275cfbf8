// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// VectorPairOrientationGoal (Zhao–Badler's orientation goal): the x and y axes of frame F
// reach the x and y axes of a world orientation R_WG.
//   r = [ R_WF(θ) e_x − g_x ;  R_WF(θ) e_y − g_y ] ∈ R⁶ (unitless: differences of unit
//   vectors), with g_x = R_WG e_x, g_y = R_WG e_y, both measured and expressed in W.
//   J = [ ω × (R_WF e_x) ; ω × (R_WF e_y) ] per column, ω the world angular Jacobian of F.
// Potential P = |r|² = 2(2 − g_x·(R e_x) − g_y·(R e_y)); smooth everywhere (no kink, unlike the
// log form of objectives/orientation_goal.h), but like every orientation potential it has
// stationary half-turn errors: a half turn about the goal's z axis (the maximum, P = 8) and
// about any axis in the goal's x–y plane (P = 4); random restarts leave them.
//
// ErrorOf (rotation, rad): the angle of R_WGᵀ R_WF. The residual determines R_WF exactly
// (u = g_x + r_x, v = g_y + r_y, R_WF = [u v u×v]), so the angle is recovered exactly from r.
// For a vector that is not such a residual (e.g. the excess a BandedGoal passes on) it reports
// the bound 2·asin(min(1, max(|r_x|, |r_y|)/√2)), which is ≥ the true angle: an axis rotated
// by α moves by |Δ| = 2 sin(α/2)·|n × e|, and |n × e_x|² + |n × e_y|² ≥ 1 for every unit n.
//
// Thread-safety: immutable; Evaluate may run concurrently with distinct Kinematics.
#pragma once

#include "objectives/frame_goal.h"

namespace ikopt {

class VectorPairOrientationGoal final : public FrameGoal {
 public:
  /// Throws std::invalid_argument naming the field if frame is invalid or R_WG is not a finite
  /// proper rotation ("vector_pair_orientation.target").
  VectorPairOrientationGoal(const Skeleton& skeleton, FrameId frame, const Eigen::Matrix3d& R_WG);

  std::string type() const override { return "vector_pair_orientation"; }
  int num_residuals() const override { return 6; }
  void Evaluate(const Kinematics& kin, Eigen::Ref<Eigen::VectorXd> r,
                Eigen::Ref<Eigen::MatrixXd>* J) const override;
  GoalError ErrorOf(const Eigen::Ref<const Eigen::VectorXd>& r) const override;

  const Eigen::Matrix3d& target() const { return R_WG_; }

 private:
  Eigen::Matrix3d R_WG_;
};

}  // namespace ikopt
