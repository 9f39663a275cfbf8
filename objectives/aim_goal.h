// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// AimGoal (look-at): an axis a_F fixed in frame F, starting at the point Q (p_FQ in F), points
// AT a world point T; the roll about the axis is free.
//   u = (p_WT − p_WQ) / max(ρ, ε),  ρ = |p_WT − p_WQ|,  ε = kMinDistance = 1e-6 m
//   r = R_WF(θ) â_F − u ∈ R³ (unitless), all vectors measured and expressed in W.
// r = 0 iff the axis points at the target (ρ ≥ ε); pointing away gives |r| = 2, the maximum,
// so the antipodal configuration is not a solution (a cross-product form |a × u| would be).
// Jacobian per column: ω × (R â) + P ∂p_WQ/∂θ with P = (I − u uᵀ)/ρ for ρ ≥ ε, and I/ε below.
// Fallback: closer than ε to the target the direction is undefined; u then shrinks linearly
// to 0 (continuous residual, |r| → 1, kink at ρ = ε, documented). The potential has rank-2
// Jacobian: rotation about the aim line does not change r (roll free).
//
// ErrorOf (rotation, rad): α = 2·asin(min(1, |r|/2)), the angle between the axis and the
// direction to the target (|R â − u| = 2 sin(α/2) for unit vectors).
//
// Thread-safety: immutable; Evaluate may run concurrently with distinct Kinematics.
#pragma once

#include "objectives/frame_goal.h"

namespace ikopt {

class AimGoal final : public FrameGoal {
 public:
  /// Closer than this (m) to the target, the aim direction fades to zero (see above).
  static constexpr double kMinDistance = 1e-6;

  /// axis_F: the aiming axis in F (normalised; any non-zero length). p_WT: target in W (m).
  /// p_FQ: the axis origin in F (m). Throws std::invalid_argument naming the field ("aim.frame",
  /// "aim.axis", "aim.target", "aim.point") on an unknown frame, zero-length axis or NaN/Inf.
  AimGoal(const Skeleton& skeleton, FrameId frame, const Eigen::Vector3d& axis_F,
          const Eigen::Vector3d& p_WT, const Eigen::Vector3d& p_FQ = Eigen::Vector3d::Zero());

  std::string type() const override { return "aim"; }
  int num_residuals() const override { return 3; }
  void Evaluate(const Kinematics& kin, Eigen::Ref<Eigen::VectorXd> r,
                Eigen::Ref<Eigen::MatrixXd>* J) const override;
  bool residual_independent_of_jacobian() const override { return true; }
  GoalError ErrorOf(const Eigen::Ref<const Eigen::VectorXd>& r) const override;

  const Eigen::Vector3d& axis() const { return a_F_; }
  const Eigen::Vector3d& target() const { return p_WT_; }

 private:
  Eigen::Vector3d a_F_, p_WT_, p_FQ_;
};

}  // namespace ikopt
