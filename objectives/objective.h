// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Objective: one goal of a Zhao–Badler problem, as a residual r(θ) ∈ R^m with an analytic
// Jacobian J = ∂r/∂θ (m × num_dofs). The potential of the goal is P = |r|²; the problem's
// objective is G(θ) = Σ wᵢ |rᵢ(θ)|² and its gradient 2 Σ wᵢ Jᵢᵀ rᵢ. The same term feeds the
// least-squares backends (residual + Jacobian), the NLP backends (value + gradient) and the
// Jacobian-method baselines.
//
// Weights belong to the problem (solver/problem.h), not to the term.
//
// Contract of Evaluate(kin, r, J):
//   - `kin` has been Update()d at the configuration θ to evaluate (kin.q() is θ).
//   - r has num_residuals() entries; every entry is written.
//   - J is nullptr (no Jacobian wanted) or points to a num_residuals() × num_dofs block that the
//     caller has ZEROED; the term adds into the columns of the DOF it depends on and leaves the
//     others alone, so the sparsity of big skeletons costs nothing.
//   - Finite input gives finite output: terms guard their own singular points (e.g. a zero-length
//     vector) with a documented, continuous fallback, never a NaN.
//
// Thread-safety: objectives are immutable after construction (no caches, no globals); one
// objective may be evaluated by many threads at once, each with its own Kinematics.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "skeleton/kinematics.h"

namespace ikopt {

/// The error of a goal, split by unit, for the tolerance tests of the solver.
struct GoalError {
  double position = 0.0;  ///< m
  double rotation = 0.0;  ///< rad
  double other = 0.0;     ///< unitless or mixed residual norm (preference terms, custom terms)
};

class Objective {
 public:
  virtual ~Objective() = default;

  /// Type name as used in goal files ("position", "orientation", ...).
  virtual std::string type() const = 0;
  /// Number of residuals m (constant for the lifetime of the term).
  virtual int num_residuals() const = 0;
  /// Residual and, if J != nullptr, its Jacobian (see the contract above).
  virtual void Evaluate(const Kinematics& kin, Eigen::Ref<Eigen::VectorXd> r,
                        Eigen::Ref<Eigen::MatrixXd>* J) const = 0;
  /// Splits a residual of this term into position / rotation / other error. The default puts
  /// |r| into `other`; Cartesian goals override it (e.g. pose: |r_p| m and |r_R| / L rad).
  virtual GoalError ErrorOf(const Eigen::Ref<const Eigen::VectorXd>& r) const {
    GoalError e;
    e.other = r.norm();
    return e;
  }
  /// Preference terms (posture, smoothness, joint-limit avoidance) are minimised but never
  /// required for a solve to count as converged.
  virtual bool is_preference() const { return false; }
  /// Appends the frames whose pose this term reads and returns true; returning false (the
  /// default) means the term may read any frame (e.g. the centre of mass). The solvers use it
  /// to run forward kinematics only over the segments that some term needs.
  virtual bool AppendFrames(std::vector<FrameId>* /*frames*/) const { return false; }
  /// Sparsity of the Jacobian, for evaluators that skip its zeros: a term whose row i has no
  /// non-zero outside column d_i (joint-space terms: posture, smoothness, joint-limit
  /// avoidance) appends d_0 … d_{m−1} (m = num_residuals()) and returns true; Evaluate then
  /// writes no other entry. False (the default): the rows may have any pattern.
  virtual bool AppendRowDofs(std::vector<int>* /*dofs*/) const { return false; }
  /// True if Evaluate writes the same residual, bit for bit, with J as without (the residual is
  /// formed before, and apart from, the Jacobian). The problem evaluator then keeps the residual
  /// of an evaluation with J for the report at that θ instead of evaluating the term again.
  /// False (the default) is always safe; the conformance test checks a term that says true.
  virtual bool residual_independent_of_jacobian() const { return false; }
};

using ObjectivePtr = std::shared_ptr<const Objective>;

/// Convenience: evaluates a term with a freshly zeroed Jacobian (tests, tools, not hot paths).
void EvaluateObjective(const Objective& objective, const Kinematics& kin, Eigen::VectorXd* r,
                       Eigen::MatrixXd* J);

}  // namespace ikopt
