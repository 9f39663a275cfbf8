// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// DistanceGoal: the distance between a point A fixed in frame F_a (p_AQ) and a point B fixed
// in frame F_b (p_BQ) stays within [d_min, d_max] (m).
//   ρ = |p_WA(θ) − p_WB(θ)|,   r = ρ − clamp(ρ, d_min, d_max) ∈ R¹ (m)
//   J = ûᵀ (∂p_WA/∂θ − ∂p_WB/∂θ) outside the range, 0 inside; û = (p_WA − p_WB)/ρ.
// Zero inside the range, linear outside (negative when too close, positive when too far);
// d_min == d_max asks for an exact distance (then r = ρ − d, smooth for ρ > 0). d_max may be
// +∞ ("at least d_min apart"). Documented kinks: ρ = d_min and ρ = d_max when d_min < d_max,
// and ρ = 0, where û is undefined: below kMinDistance the Jacobian uses û = e_x of W (a
// subgradient of ρ; the residual itself stays continuous).
// Use: keep both hands 0.3 m apart on a box, a tool within reach of a marker, elbows clear of
// the torso. ErrorOf: position = |r| (m).
//
// Thread-safety: immutable; Evaluate may run concurrently with distinct Kinematics.
#pragma once

#include <limits>

#include "objectives/objective.h"

namespace ikopt {

class DistanceGoal final : public Objective {
 public:
  static constexpr double kMinDistance = 1e-12;  ///< m, see the fallback above

  /// Throws std::invalid_argument naming the field ("distance.frame", "distance.other_frame",
  /// "distance.point", "distance.other_point", "distance.min", "distance.max") on an unknown
  /// frame, NaN/Inf points, d_min < 0 or not finite, d_max NaN, or d_min > d_max.
  DistanceGoal(const Skeleton& skeleton, FrameId frame_a, const Eigen::Vector3d& p_AQ,
               FrameId frame_b, const Eigen::Vector3d& p_BQ, double d_min,
               double d_max = std::numeric_limits<double>::infinity());

  std::string type() const override { return "distance"; }
  int num_residuals() const override { return 1; }
  void Evaluate(const Kinematics& kin, Eigen::Ref<Eigen::VectorXd> r,
                Eigen::Ref<Eigen::MatrixXd>* J) const override;
  GoalError ErrorOf(const Eigen::Ref<const Eigen::VectorXd>& r) const override;
  bool AppendFrames(std::vector<FrameId>* frames) const override {
    frames->push_back(frame_a_);
    frames->push_back(frame_b_);
    return true;
  }

  double min_distance() const { return d_min_; }
  double max_distance() const { return d_max_; }

 private:
  FrameId frame_a_, frame_b_;
  Eigen::Vector3d p_AQ_, p_BQ_;
  double d_min_, d_max_;
};

}  // namespace ikopt
