// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// The classic Jacobian-method IK solvers, as LocalSolvers behind the same interface as ours,
// so that they are compared under the same restarts, tolerances, budgets and success re-check.
//
// They all iterate on the stacked weighted residual r(x) and Jacobian J = ∂r/∂x (m × k) of
// ProblemEvaluator, i.e. every goal of the problem at once (several effectors, positions and
// orientations). The task-space error is e = −r (the step that would zero a linearised r), and
// one iteration is x ← Clamp(x + Δx) with, per method:
//
//   "jt"           Jacobian transpose:  Δx = α Jᵀe,  α = ⟨e, JJᵀe⟩ / |JJᵀe|²  (Buss 2004: the
//                  step that minimises |e − α JJᵀe| along the transpose direction).
//   "pinv"         pseudo-inverse (Girard & Maciejewski 1985):  Δx = J⁺e + (I − J⁺J) z, with
//                  J⁺ from the SVD (singular values below pinv_threshold·σ_max dropped) and the
//                  optional null-space posture term z = −k_ns (x − x_rest) (x_rest = the seed
//                  of the problem; off by default: k_ns = 0).
//   "dls"          damped least squares, fixed λ:  Δx = Jᵀ(JJᵀ + λ²I)⁻¹e  (Wampler 1986,
//                  Nakamura & Hanafusa 1986).
//   "dls-adaptive" damped least squares with λ adapted to the smallest singular value σ_min
//                  (Maciejewski & Klein 1988):  λ² = λ_max² (1 − (σ_min/ε)²) if σ_min < ε,
//                  else 0 (the pseudo-inverse far from singularities);
//                  Δx = Σᵢ σᵢ/(σᵢ² + λ²) (uᵢᵀe) vᵢ.
//   "sdls"         selectively damped least squares (Buss & Kim 2005): per singular triple
//                  (σᵢ, uᵢ, vᵢ), with the rows grouped into 3-row "effectors" ℓ,
//                    Nᵢ = Σ_ℓ |uᵢ,ℓ|,  Mᵢ = σᵢ⁻¹ Σ_j |vⱼᵢ| Σ_ℓ |J_ℓ,j|,
//                    γᵢ = min(1, Nᵢ/Mᵢ) γ_max,  φᵢ = ClampMaxAbs(σᵢ⁻¹ (uᵢᵀe) vᵢ, γᵢ),
//                  Δx = ClampMaxAbs(Σᵢ φᵢ, γ_max), γ_max = π/4 as in the paper.
//
// Step-size safeguards, as the literature does: for jt, pinv, dls and dls-adaptive the error of
// each 3-row effector block is clamped to |e_ℓ| ≤ max_target_step (Buss's ClampMag, D_max) and
// the joint step to |Δx|∞ ≤ max_joint_step; sdls uses its own per-direction clamps above.
//
// Joint limits are handled the classic way, by CLAMPING each coordinate to [lower, upper] after
// every step (clamps_limits() is true). That is the behaviour being compared against ikopt's
// bound-constrained solvers; the answers are within the bounds by construction, but the clamp
// throws away the part of the step that pointed out of the box, so these methods stall on
// limits where a bound-constrained method slides along them.
//
// Stops: every goal within tolerance (kGoalsMet); a clamped step below
// options.step_tolerance·(|x| + step_tolerance) (kStationary); the iteration or evaluation
// budget (kIterations); the deadline (kTime); a non-finite value (kNumerical).
// Linear constraints and hard goals are not supported (Unsupported() says so).
//
// Thread-safety: a solver object is used by one thread at a time (it keeps scratch).
#pragma once

#include <Eigen/Core>
#include <string>

#include "solver/local_solver.h"

namespace ikopt {

/// Which classic method a JacobianMethodSolver runs (see the file comment).
enum class JacobianMethod {
  kTranspose,           ///< "jt"
  kPseudoInverse,       ///< "pinv"
  kDampedLeastSquares,  ///< "dls"
  kAdaptiveDamping,     ///< "dls-adaptive"
  kSelectiveDamping,    ///< "sdls"
};

/// Command-line name of a method ("jt", "pinv", "dls", "dls-adaptive", "sdls").
const char* JacobianMethodName(JacobianMethod method);

/// Knobs of the Jacobian methods. Units follow the residual: metres for position rows, and
/// (length scale × radians) for orientation rows; joint steps in rad or m.
struct JacobianMethodOptions {
  double max_target_step = 0.2;                ///< D_max: clamp of |e_ℓ| per 3-row block (> 0)
  double max_joint_step = 0.7853981633974483;  ///< γ_max = π/4: clamp of |Δx|∞ (> 0)
  double damping = 0.05;                       ///< dls: fixed λ (> 0)
  double max_damping = 0.1;                    ///< dls-adaptive: λ_max (> 0)
  double singular_region = 0.1;  ///< dls-adaptive: ε, damping starts below σ_min = ε
  double pinv_threshold = 1e-6;  ///< pinv: relative singular-value cut-off
  double null_space_gain = 0.0;  ///< pinv: k_ns of the posture term (≥ 0; 0 = off)
};

/// A classic Jacobian method as a LocalSolver. Construction throws std::invalid_argument naming
/// the field if an option is not finite or out of range.
class JacobianMethodSolver final : public LocalSolver {
 public:
  explicit JacobianMethodSolver(JacobianMethod method, const JacobianMethodOptions& options = {});

  std::string name() const override { return JacobianMethodName(method_); }
  std::string Unsupported(const ProblemEvaluator& ev) const override;
  LocalOutcome Minimize(ProblemEvaluator& ev, const Eigen::VectorXd& x0,
                        const LocalBudget& budget) override;
  /// True: these methods clamp to the limits after each step (see the file comment).
  bool clamps_limits() const override { return true; }

  JacobianMethod method() const { return method_; }
  const JacobianMethodOptions& options() const { return options_; }

 private:
  // Writes the (unclamped-in-joint-space) step for task error e_ at J_ into dx_.
  void Step(const Eigen::VectorXd& x, const Eigen::VectorXd& x_rest);

  JacobianMethod method_;
  JacobianMethodOptions options_;
  // Scratch kept between iterations and attempts.
  Eigen::VectorXd r_, e_, dx_, x_, x_new_, w_;
  Eigen::MatrixXd J_, A_;
};

}  // namespace ikopt
