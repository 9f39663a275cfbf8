// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// JointLimitAvoidanceGoal (soft): keeps joints out of a margin near their limits. For every
// selected DOF with finite limits l_i < u_i, with margin m_i = f · (u_i − l_i), f ∈ (0, ½]:
//   r_i = √k · ( max(0, θ_i − (u_i − m_i)) − max(0, (l_i + m_i) − θ_i) ) / m_i   (unitless)
//   J_i,i = √k / m_i inside a margin zone, 0 in the middle band [l_i + m_i, u_i − m_i].
// Zero in the middle band, growing linearly to ±√k at the limit (and beyond, if the limits
// given here are wider than the solver's bounds), so the potential P = Σ r_i² is C¹ (quadratic
// in the margin zones). Documented kinks: the band edges θ_i = l_i + m_i, u_i − m_i (and, for
// f = ½, the mid point). Unbounded and locked DOF (l_i = u_i) are skipped.
// A preference: minimised, never required for convergence. Use: stay away from wrist limits
// so that the next target along a path remains reachable. ErrorOf: other = |r|.
//
// Thread-safety: immutable; Evaluate may run concurrently with distinct Kinematics.
#pragma once

#include <string>
#include <vector>

#include "objectives/objective.h"

namespace ikopt {

class JointLimitAvoidanceGoal final : public Objective {
 public:
  /// Limits lower/upper (size num_dofs(), rad or m; ±∞ allowed: such DOF are skipped), e.g.
  /// the skeleton's or a problem's JointBounds. dofs: DOF names to include (empty: every DOF
  /// with finite, distinct limits). Throws std::invalid_argument naming the field:
  /// "joint_limit_avoidance.margin" (not in (0, 0.5]), ".stiffness" (not > 0), ".joints"
  /// (unknown name, or a named DOF without finite distinct limits, or no DOF at all),
  /// ".lower"/".upper" (wrong size, NaN, lower > upper).
  JointLimitAvoidanceGoal(const Skeleton& skeleton, const Eigen::VectorXd& lower,
                          const Eigen::VectorXd& upper, double margin_fraction = 0.1,
                          double stiffness = 1.0, const std::vector<std::string>& dofs = {});
  /// The skeleton's own limits.
  explicit JointLimitAvoidanceGoal(const Skeleton& skeleton, double margin_fraction = 0.1,
                                   double stiffness = 1.0,
                                   const std::vector<std::string>& dofs = {});

  std::string type() const override { return "joint_limit_avoidance"; }
  int num_residuals() const override { return static_cast<int>(dofs_.size()); }
  void Evaluate(const Kinematics& kin, Eigen::Ref<Eigen::VectorXd> r,
                Eigen::Ref<Eigen::MatrixXd>* J) const override;
  bool is_preference() const override { return true; }
  /// Reads θ only, no frame pose.
  bool AppendFrames(std::vector<FrameId>* /*frames*/) const override { return true; }
  /// Row i depends on DOF dofs()[i] only.
  bool AppendRowDofs(std::vector<int>* dofs) const override {
    dofs->insert(dofs->end(), dofs_.begin(), dofs_.end());
    return true;
  }

  const std::vector<int>& dofs() const { return dofs_; }

 private:
  std::vector<int> dofs_;
  std::vector<double> low_edge_, high_edge_, inv_margin_;
  double sqrt_k_;
};

}  // namespace ikopt
