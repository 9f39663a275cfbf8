// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Level refinement: the lexicographic part of a prioritised solve (SolverOptions::priorities =
// kLexicographic). The restart attempts solve level 0 alone; this refines their answer level by
// level, l = 1 … L−1, each time minimising
//     ½ |r_l(x)|²   over the solution set of the levels above,
// where "the levels above" are the held rows h(x) = [r_0; …; r_{l−1}] (weighted soft residuals),
// the hard terms and the linear constraints that are active, within the bounds on x.
//
// One iteration at x (free set F: variables not held at a bound by the step):
//   correction   δ_h = −Mᵀ (M Mᵀ + ε I)⁻¹ h          (M = ∂h/∂x on F; Gauss–Newton on the held rows)
//   level step   Δ   = argmin ½|J_l Δ + r_l + J_l δ_h|² + ½ μ |Δ|²   subject to  M Δ = 0
//                    = −(u + Y λ),  u = H⁻¹ J_lᵀ b,  Y = H⁻¹ Mᵀ,  (M Y) λ = −M u,
//                      H = J_lᵀ J_l + μ I          (a null-space step through its KKT system)
//   trial        x⁺ = clamp(x + δ_h + Δ); if the held rows grew, second-order corrections
//                x⁺ ← clamp(x⁺ − M⁺ᵀ(M⁺M⁺ᵀ + εI)⁻¹ h(x⁺)) with M⁺ = ∂h/∂x at x⁺: up to three,
//                and up to eight while each quarters |h| (Newton's method converging from a
//                long step is worth finishing; rejecting the step would cost a new one).
//   accept       when every held level is still held (a level whose goals were met at the
//                start stays within its tolerances; any held level keeps
//                |h_j| ≤ |h_j*|(1 + 1e-6) + 1e-9, * = at the start of the refinement), hard terms
//                and linear constraints still hold, and ½|r_l|² decreased. μ follows the gain
//                ratio of level l as in the lean LM (solver/lm_solver.h).
// A level stops when its goals are met (goal levels), when its gradient projected on the
// null space of M is below 1e-6 of its first value, the step is negligible or its predicted
// gain is below 1e-8 of the level's cost (stationary: "converged" for a preference level), or
// after SolverOptions::max_refine_iterations. The prediction is the step's own model,
// −(gᵀd + ½ dᵀ(J_lᵀJ_l + C) d) with the learnt curvature C; a step the bounds cut that is
// predicted to lose more than that is refused and the next one damped, not taken for a stop.
//
// The departure from Zhao–Badler's single weighted sum is described in docs/architecture.md.
// Thread-safety: a function of its arguments; the evaluator is the caller's (one per thread).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "solver/local_solver.h"
#include "solver/problem_evaluator.h"

namespace ikopt {

struct LevelRefinement {
  Eigen::VectorXd x;             ///< refined reduced variables, within the bounds
  std::vector<int> iterations;   ///< per internal level (level 0: 0)
  std::vector<bool> stationary;  ///< per internal level: stopped at a stationary point or met
  bool time_up = false;
  bool numerical = false;        ///< a non-finite residual: x is the last good point
};

/// The storage a refinement works on, kept between calls (the Solver keeps one): once it has
/// served a problem of these sizes, a refinement on an arm (≤ 16 variables) allocates only
/// when a step falls back to the rank-revealing QR or a buffer must grow (8–18 allocations
/// over 60 Panda or iiwa14 posture solves; docs/benchmarks.md). One per thread.
class RefinementWorkspace {
 public:
  RefinementWorkspace();
  ~RefinementWorkspace();
  RefinementWorkspace(RefinementWorkspace&&) noexcept;
  RefinementWorkspace& operator=(RefinementWorkspace&&) noexcept;
  struct Scratch;  // solver/level_refinement.cc

 private:
  friend void RefineLevels(ProblemEvaluator&, const Eigen::VectorXd&, const LocalBudget&,
                           RefinementWorkspace*, LevelRefinement*);
  std::unique_ptr<Scratch> s_;
};

/// Refines x0 (the level-0 answer) on levels 1 … L−1 of `ev`. Leaves ev with all levels
/// active. Never throws; returns x0 itself when L = 1.
LevelRefinement RefineLevels(ProblemEvaluator& ev, const Eigen::VectorXd& x0,
                             const LocalBudget& budget);
/// The same into *out, on the storage of *ws and *out (x0 must not alias out->x).
void RefineLevels(ProblemEvaluator& ev, const Eigen::VectorXd& x0, const LocalBudget& budget,
                  RefinementWorkspace* ws, LevelRefinement* out);

}  // namespace ikopt
