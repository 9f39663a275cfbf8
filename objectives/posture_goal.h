// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// PostureGoal (Zhao–Badler's joint "rigidity" toward a rest pose): every DOF with stiffness
// k_i > 0 is pulled toward its rest value.
//   r_i = √k_i (θ_i − θ_rest,i)  (one residual per DOF with k_i > 0, in DOF order)
//   J_i,j = √k_i if j is that DOF, else 0.   P = Σ k_i (θ_i − θ_rest,i)².
// Units: θ in rad or m as the DOF; k in 1/rad² or 1/m², so r is unitless. Smooth; no angle
// wrapping (a continuous joint at rest + 2π is not at rest: pick the rest value near the seed).
// A preference: minimised, never required for a solve to count as converged. Use: keep a
// redundant arm near a comfortable pose, keep an animated character's spine straight.
// ErrorOf: other = |r|.
//
// Thread-safety: immutable; Evaluate may run concurrently with distinct Kinematics.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "objectives/objective.h"

namespace ikopt {

class PostureGoal final : public Objective {
 public:
  /// Full vectors (size num_dofs()). Throws std::invalid_argument naming the field
  /// ("posture.rest", "posture.stiffness") on a wrong size, NaN/Inf, a negative stiffness, or
  /// all stiffnesses zero.
  PostureGoal(const Skeleton& skeleton, const Eigen::VectorXd& rest,
              const Eigen::VectorXd& stiffness);

  /// By DOF name: rest values default to the skeleton's mid-limit configuration
  /// (Skeleton::MidConfiguration), stiffnesses to `default_stiffness`; the maps override
  /// them. Throws as above and on an unknown DOF name ("posture.rest", "posture.stiffness").
  static PostureGoal FromNames(const Skeleton& skeleton, const std::map<std::string, double>& rest,
                               const std::map<std::string, double>& stiffness,
                               double default_stiffness = 1.0);

  std::string type() const override { return "posture"; }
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

  /// DOF indices with a residual, ascending.
  const std::vector<int>& dofs() const { return dofs_; }

 private:
  std::vector<int> dofs_;
  std::vector<double> rest_, sqrt_k_;
};

}  // namespace ikopt
