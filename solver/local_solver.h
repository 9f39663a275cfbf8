// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// LocalSolver: one attempt from one start point. Every backend (lean LM, Ceres, NLopt, the
// Jacobian-method baselines) implements only this; the restarts, modes, budgets, success
// re-check and the SolveResult are shared (the restart driver in solver/solver.cc), so all are compared alike.
#pragma once

#include <Eigen/Core>
#include <chrono>
#include <optional>
#include <string>

#include "solver/problem_evaluator.h"

namespace ikopt {

/// What one attempt may spend.
struct LocalBudget {
  int max_iterations = 100;
  int max_evaluations = 0;  ///< 0: no limit
  std::optional<std::chrono::steady_clock::time_point> deadline;
  bool TimeUp() const { return deadline && std::chrono::steady_clock::now() >= *deadline; }
};

/// Why an attempt stopped, and where.
struct LocalOutcome {
  enum class Stop {
    kGoalsMet,      ///< every goal within tolerance (checked on the stacked residual)
    kStationary,    ///< a stationary point / no further progress possible
    kIterations,    ///< iteration or evaluation budget used up
    kTime,          ///< deadline passed
    kNumerical,     ///< non-finite value or backend failure
  };
  Eigen::VectorXd x;  ///< reduced variables, within the bounds
  Stop stop = Stop::kStationary;
  int iterations = 0;
  std::string message;  ///< backend detail (e.g. NLopt's return code)
};

/// The attempt that failed without a point to show (the backend could not be set up for the
/// problem, or it threw): kNumerical at the start point x0, with `message`.
LocalOutcome FailedAttempt(const Eigen::VectorXd& x0, const std::string& message);

/// The attempt of a backend with nothing to move (no free variable, or no freedom left by the
/// equalities): the start point x itself, judged on the stacked residual (one evaluation).
/// kNumerical with "<solver>: non-finite residual at the start point" if a term is not finite
/// there, kGoalsMet if every goal is met, else kStationary. Constraints are not looked at: a
/// backend that has them turns kGoalsMet into kStationary where they do not hold.
LocalOutcome OutcomeAtStartPoint(ProblemEvaluator& ev, const Eigen::VectorXd& x,
                                 const std::string& solver);

class LocalSolver {
 public:
  virtual ~LocalSolver() = default;
  /// Name as used on the command line ("lm", "ceres", "nlopt-slsqp", ...).
  virtual std::string name() const = 0;
  /// Empty if this backend can solve the problem; otherwise a clear reason (e.g. "lm: linear
  /// inequality constraints need the nlopt backend"). Never silently drops a constraint.
  virtual std::string Unsupported(const ProblemEvaluator& ev) const = 0;
  /// Called once per Solve before the attempts (keep what can be kept across restarts).
  virtual void Prepare(ProblemEvaluator& /*ev*/) {}
  /// One attempt from x0 (within the bounds). Must not throw; must return x within bounds.
  virtual LocalOutcome Minimize(ProblemEvaluator& ev, const Eigen::VectorXd& x0,
                                const LocalBudget& budget) = 0;
  /// Minimize() into caller storage: `out` is overwritten whole, and its buffers (x, message)
  /// are reused, so a backend that overrides this allocates nothing per attempt in steady state
  /// (the lean LM does; the restart driver calls this). The default calls Minimize().
  virtual void MinimizeInto(ProblemEvaluator& ev, const Eigen::VectorXd& x0,
                            const LocalBudget& budget, LocalOutcome* out) {
    *out = Minimize(ev, x0, budget);
  }
  /// True if this backend clamps to the limits after a step (classic Jacobian methods): the
  /// driver then reports its answers as they are. Ours return false.
  virtual bool clamps_limits() const { return false; }
};

}  // namespace ikopt
