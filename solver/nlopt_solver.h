// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// NloptSolver: one attempt of the restart driver solved by a gradient-based NLopt algorithm.
// This header does not include NLopt (it stays a private dependency of ikopt).
//
// The nonlinear program handed to NLopt, over the free DOF x ∈ R^k of ProblemEvaluator
// (locked DOF, lower == upper, are removed before NLopt sees the bounds: NLopt rejects equal
// bounds):
//   minimise   f(x) = Σ_soft wᵢ |rᵢ(x)|² = |r(x)|²,   ∇f = 2 Jᵀ r   (r, J: stacked residual)
//   subject to lower ≤ x ≤ upper                                   (bounds, every algorithm)
//              A_eq x = b_eq                                       (linear equalities)
//              A_in x ≤ b_in                                       (linear inequalities)
//              −tol_j ≤ r_j(x) ≤ tol_j for every row j of a hard goal, as the pair
//              r_j − tol_j ≤ 0, −r_j − tol_j ≤ 0                   (hard goals)
// (locked DOF folded into b). Algorithms and what each accepts (Unsupported() rejects the rest):
//   "nlopt", "nlopt-slsqp"  LD_SLSQP  bounds, linear =/≤, hard goals     (the default of nlopt)
//   "nlopt-mma"             LD_MMA    bounds, linear ≤
//   "nlopt-ccsaq"           LD_CCSAQ  bounds, linear ≤
// (MMA and CCSAQ could take the hard-goal pairs in principle, but those are near equalities
// on which their conservative approximations crawl: measured ~10 ms per evaluation and no
// convergence in 9000 evaluations on a Panda hard position goal, so they are refused.)
//   "nlopt-lbfgs"           LD_LBFGS  bounds only
// Stops (LocalOutcome::Stop): the objective callback force-stops NLopt at the first point where
// every goal is within tolerance and every constraint holds (kGoalsMet; that point is
// returned); NLopt's ftol/xtol or roundoff-limited (kStationary); maxeval (kIterations);
// maxtime (kTime); failures, non-finite values (kNumerical, message gives NLopt's reason).
// Budget: NLopt counts evaluations, not iterations: an attempt may use max_iterations objective
// evaluations (reported as its iterations), capped by what is left of max_evaluations; the
// deadline becomes NLopt's maxtime. step_tolerance is NLopt's xtol_rel.
// A non-finite residual makes the objective return a huge finite value (so line searches back
// off); an attempt that starts at such a point stops with kNumerical. NLopt's exceptions
// (roundoff_limited, forced_stop, std::exception) never escape Minimize().
//
// Thread-safety: one NloptSolver per thread.
#pragma once

#include <memory>
#include <string>

#include "solver/local_solver.h"

namespace ikopt {

enum class NloptAlgorithm { kSlsqp, kLbfgs, kMma, kCcsaq };

class NloptSolver final : public LocalSolver {
 public:
  /// `name` is what name() reports (empty: "nlopt-slsqp", "nlopt-lbfgs", ...).
  explicit NloptSolver(NloptAlgorithm algorithm = NloptAlgorithm::kSlsqp, std::string name = "");
  ~NloptSolver() override;
  NloptSolver(const NloptSolver&) = delete;
  NloptSolver& operator=(const NloptSolver&) = delete;

  std::string name() const override { return name_; }
  std::string Unsupported(const ProblemEvaluator& ev) const override;
  void Prepare(ProblemEvaluator& ev) override;
  LocalOutcome Minimize(ProblemEvaluator& ev, const Eigen::VectorXd& x0,
                        const LocalBudget& budget) override;

  NloptAlgorithm algorithm() const { return algorithm_; }

 private:
  struct Impl;
  NloptAlgorithm algorithm_;
  std::string name_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ikopt
