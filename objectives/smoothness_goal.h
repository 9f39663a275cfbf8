// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// SmoothnessGoal: joints stay close to the previous frame's solution θ_prev (animation,
// tracking), so that consecutive frames do not jump between equally good solutions.
//   r_i = √k_i (θ_i − θ_prev,i)  (one residual per DOF with k_i > 0, in DOF order)
//   J_i,j = √k_i if j is that DOF, else 0.
// Units as PostureGoal (k in 1/rad² or 1/m², r unitless). Smooth; no angle wrapping. A
// preference (never required for convergence). Build a new term per frame with the last
// solution (terms are immutable). ErrorOf: other = |r|.
//
// Thread-safety: immutable; Evaluate may run concurrently with distinct Kinematics.
#pragma once

#include <vector>

#include "objectives/objective.h"

namespace ikopt {

class SmoothnessGoal final : public Objective {
 public:
  /// previous: a full configuration (num_dofs()); stiffness: per DOF (num_dofs()). Throws
  /// std::invalid_argument naming the field ("smoothness.previous", "smoothness.stiffness") on
  /// a wrong size, NaN/Inf, a negative stiffness, or all stiffnesses zero.
  SmoothnessGoal(const Skeleton& skeleton, const Eigen::VectorXd& previous,
                 const Eigen::VectorXd& stiffness);
  /// The same stiffness k ≥ 0 for every DOF.
  SmoothnessGoal(const Skeleton& skeleton, const Eigen::VectorXd& previous, double stiffness = 1.0);

  std::string type() const override { return "smoothness"; }
  int num_residuals() const override { return static_cast<int>(dofs_.size()); }
  void Evaluate(const Kinematics& kin, Eigen::Ref<Eigen::VectorXd> r,
                Eigen::Ref<Eigen::MatrixXd>* J) const override;
  bool is_preference() const override { return true; }
  /// Reads θ only, no frame pose.
  bool AppendFrames(std::vector<FrameId>* /*frames*/) const override { return true; }
  /// Row i depends on DOF i of its residual list only (one entry per row).
  bool AppendRowDofs(std::vector<int>* dofs) const override {
    dofs->insert(dofs->end(), dofs_.begin(), dofs_.end());
    return true;
  }

 private:
  std::vector<int> dofs_;
  std::vector<double> previous_, sqrt_k_;
};

}  // namespace ikopt
