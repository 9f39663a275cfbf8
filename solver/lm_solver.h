// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// LmSolver ("lm"): the lean path for small dense problems. A projected Levenberg–Marquardt
// method with an active set, written for ~7–40 variables where a full ceres::Solve set-up
// (~35 µs) would dominate a ~0.5 µs kinematics pass.
//
// One iteration at x (bounds l ≤ x ≤ u, stacked residual r, Jacobian J, g = Jᵀr, H = JᵀJ):
//   1. active set A = { i : x_i = l_i and g_i > 0, or x_i = u_i and g_i < 0 } (the bound is
//      binding: the descent direction points out of the box); free set F = the rest;
//   2. solve (H_FF + μ I) δ_F = −g_F by Cholesky, δ_A = 0 — or, when there are fewer residuals
//      m than free variables, the identical δ_F = −J_Fᵀ (J_F J_Fᵀ + μ I)⁻¹ r (m × m): memory
//      and time O(m²k), so a 10 000-DOF chain with one effector goal stays cheap;
//   3. trial x' = P(x + δ), P the projection onto the box (a bound-constrained step: the
//      trial point is feasible by construction, nothing is clamped after acceptance);
//   4. gain ratio ρ = (½|r|² − ½|r'|²) / (−gᵀd − ½ |J d|²), d = x' − x (for a step no bound
//      cut, the same prediction as ½(μ|δ|² − gᵀδ), without the product J d); accept if ρ > 0 and
//      update μ as Nielsen (μ ← μ max(⅓, 1 − (2ρ − 1)³)); else μ ← μ ν, ν ← 2ν.
//      Start: μ₀ = 0.1 · clamp(½|r₀|², 1e-6, 1) · max diag(H) — cautious far from the goal,
//      Gauss–Newton-like for a warm start (lm_solver.cc has the measurements).
// Stops when every goal is within tolerance, when stalled (SolverOptions::stall_ratio/steps: a
// local minimum with goals unmet is left early so that a restart can find the global one), (projected gradient or
// step below tolerance, or μ beyond 1e12 relative: no descent possible), or at the budget.
// Linear constraints and hard goals are not supported (Unsupported() says so; "default" routes
// such problems to NLopt SLSQP).
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <vector>

#include "solver/local_solver.h"

namespace ikopt {

class LmSolver final : public LocalSolver {
 public:
  std::string name() const override { return "lm"; }
  std::string Unsupported(const ProblemEvaluator& ev) const override;
  LocalOutcome Minimize(ProblemEvaluator& ev, const Eigen::VectorXd& x0,
                        const LocalBudget& budget) override;
  /// Allocates nothing once its scratch and `out` are sized (steady state).
  void MinimizeInto(ProblemEvaluator& ev, const Eigen::VectorXd& x0, const LocalBudget& budget,
                    LocalOutcome* out) override;

 private:
  // Scratch kept between attempts and solves (no allocation once sized). A_, delta_ and JF_
  // are flat buffers under the step's compact maps (the free set changes size).
  Eigen::VectorXd r_, r_try_, g_, h_, x_, x_try_, d_, Jd_, y_;
  Eigen::VectorXd A_, delta_, JF_;
  Eigen::MatrixXd J_, J_try_;
  std::vector<int> free_idx_;
};

}  // namespace ikopt
