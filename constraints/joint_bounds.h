// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// JointBounds: joint limits as bounds lower ≤ θ ≤ upper (rad or m), per DOF.
// Taken from the model and overridable per problem; ±infinity means unbounded. A DOF with
// lower == upper is locked: the solvers remove it from their variables and hold it exactly.
// Bounds are never enforced by clamping after a step: every backend treats them as bounds.
#pragma once

#include <Eigen/Core>
#include <string>

#include "skeleton/skeleton.h"

namespace ikopt {

class JointBounds {
 public:
  /// The model's limits.
  explicit JointBounds(const Skeleton& skeleton);

  /// Overrides the bounds of one DOF (joint or DOF name). Throws std::invalid_argument naming
  /// the DOF on an unknown name, NaN, or lower > upper.
  void Set(const Skeleton& skeleton, const std::string& dof, double lower, double upper);
  /// Locks a DOF at `value` (lower = upper = value). Throws on an unknown name or non-finite.
  void Lock(const Skeleton& skeleton, const std::string& dof, double value);

  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }
  int size() const { return static_cast<int>(lower_.size()); }
  bool is_locked(int dof) const { return lower_[dof] == upper_[dof]; }
  /// Largest amount by which q leaves the bounds (0 inside).
  double Violation(const Eigen::Ref<const Eigen::VectorXd>& q) const;
  /// q projected onto the box.
  Eigen::VectorXd Project(const Eigen::Ref<const Eigen::VectorXd>& q) const;

 private:
  Eigen::VectorXd lower_, upper_;
};

}  // namespace ikopt
