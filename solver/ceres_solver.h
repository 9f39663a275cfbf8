// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// CeresSolver ("ceres": Levenberg–Marquardt, "ceres-dogleg": Powell's dogleg): one attempt of
// the restart driver solved by Ceres Solver's trust-region minimiser. This header does not
// include Ceres (it stays a private dependency of ikopt).
//
// The problem handed to Ceres:
//   one parameter block x ∈ R^k (the free DOF of ProblemEvaluator; locked DOF never reach
//   Ceres), cost ½|r(x)|² with r the stacked weighted residual of the soft terms, evaluated
//   with one forward-kinematics pass per point (ProblemEvaluator::Evaluate) and its analytic
//   Jacobian J = ∂r/∂x (m × k, handed to Ceres row-major). Every point is evaluated with its
//   Jacobian and cached, so Ceres's "cost only, then Jacobian at the accepted point" costs one
//   kinematics pass, not two.
//   - Joint limits are parameter bounds (SetParameterLowerBound/UpperBound; infinite ones are
//     skipped): Ceres projects each trial point onto the box, nothing is clamped afterwards.
//   - options.huber_loss > 0: one residual block per term (same cache, still one kinematics
//     pass per point) and ceres::HuberLoss(huber_loss) on each goal term (not on preferences),
//     so one conflicting goal cannot dominate the others.
//   - Linear equalities A x = b by elimination on a manifold: for each equality one pivot DOF
//     without finite limits is made dependent, x_D = A_D⁻¹ (b − A_I x_I); the tangent space
//     is the independent DOF x_I, whose bounds are kept (the manifold's Plus projects x_I onto
//     its box and then recomputes x_D, so the equalities hold to round-off at every point). If
//     the equalities cannot be solved for DOF without finite limits, Unsupported() says so and
//     points to nlopt.
//   - Linear inequalities and hard goals are not supported (Unsupported()).
// Stops (mapped to LocalOutcome::Stop): every goal within tolerance on the residual of a point
// Ceres evaluated (kGoalsMet, checked by an IterationCallback after each iteration: the early
// stop that makes Ceres competitive), Ceres convergence (function/gradient/parameter tolerance:
// kStationary), the stall test of the lean LM (stall_steps accepted steps in a row each
// removing less than stall_ratio of the cost: a local minimum with goals unmet, given up so the
// driver restarts; kStationary), max_iterations (kIterations), max_evaluations (kIterations;
// may overshoot by the one evaluation of the iteration in progress), the deadline (kTime),
// failure (kNumerical).
// Trust region: Levenberg damping (Ceres's jacobi_scaling off, min_lm_diagonal =
// max_lm_diagonal = 1, so the LM system is (JᵀJ + I/radius) δ = −g and dogleg's region is
// |δ| ≤ radius in rad or m), LM's initial radius 1/(0.1 max diag(JᵀJ)) at the start point (the
// lean LM's μ₀), dogleg's 1, non-monotonic steps. Ceres's default Marquardt scaling
// diag(JᵀJ) left nearly undamped the joints whose Jacobian columns vanish at a singular start
// and crawled (docs/benchmarks.md, "Ceres: damping and initial trust region").
// Options read: max_iterations, gradient_tolerance (Ceres's projected-gradient max-norm test),
// step_tolerance (Ceres's parameter_tolerance), stall_ratio, stall_steps, dogleg ("ceres"
// only), huber_loss.
//
// Cost: Prepare() builds the ceres::Problem once per Solve; each attempt sets x and calls
// ceres::Solve, whose own preprocessing (reduced program, evaluator, dense linear solver) is
// paid per attempt — see docs/benchmarks.md for the measured per-call overhead.
//
// Thread-safety: one CeresSolver per thread (Ceres runs single-threaded inside).
#pragma once

#include <memory>
#include <string>

#include "solver/local_solver.h"

namespace ikopt {

class CeresSolver final : public LocalSolver {
 public:
  /// dogleg = false: "ceres" (Levenberg–Marquardt, or dogleg if SolverOptions::dogleg);
  /// dogleg = true: "ceres-dogleg".
  explicit CeresSolver(bool dogleg = false);
  ~CeresSolver() override;
  CeresSolver(const CeresSolver&) = delete;
  CeresSolver& operator=(const CeresSolver&) = delete;

  std::string name() const override { return dogleg_ ? "ceres-dogleg" : "ceres"; }
  std::string Unsupported(const ProblemEvaluator& ev) const override;
  void Prepare(ProblemEvaluator& ev) override;
  LocalOutcome Minimize(ProblemEvaluator& ev, const Eigen::VectorXd& x0,
                        const LocalBudget& budget) override;

 private:
  struct Impl;
  bool dogleg_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ikopt
