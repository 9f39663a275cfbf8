// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Solver: a backend behind one interface. Solve() never throws and never aborts; it returns
// an honest SolveResult (status re-checked against tolerances and bounds by ikopt).
//
// Thread-safety: a Solver object is used by one thread at a time (it keeps scratch between
// solves); many solvers may share one Skeleton and one Problem.
//
// Names (MakeSolver):
//   "default"       the recommended backend: "lm" when the problem has no linear constraints
//                   and no hard goals, else "nlopt" (SLSQP)
//   "lm"            lean projected Levenberg–Marquardt, dense, small problems (solver/lm_solver.h)
//   "ceres", "ceres-dogleg"                       Ceres Solver trust region (solver/ceres_solver.h)
//   "nlopt", "nlopt-slsqp", "nlopt-lbfgs", "nlopt-mma", "nlopt-ccsaq"          (solver/nlopt_solver.h)
//   Jacobian-method baselines: "jt", "pinv", "dls", "dls-adaptive", "sdls"     (solver/jacobian_methods.h)
#pragma once

#include <chrono>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "solver/level_refinement.h"
#include "solver/local_solver.h"
#include "solver/problem.h"
#include "solver/solve_result.h"
#include "solver/solver_names.h"
#include "solver/solver_options.h"

namespace ikopt {

class Solver {
 public:
  /// Wraps a local solver in the shared restart driver.
  explicit Solver(std::unique_ptr<LocalSolver> local);
  virtual ~Solver() = default;
  std::string name() const;
  /// Solves. Never throws.
  [[nodiscard]] SolveResult Solve(const Problem& problem, const SolverOptions& options);
  /// Solves into `result`, reusing its storage (and this solver's compiled problem and scratch):
  /// the same answer as Solve(). On the default path (lm, one priority level, no collision
  /// goal) a solve allocates nothing on the heap once an earlier solve with the same
  /// skeleton and problem sizes has sized the buffers: call it in a loop with one SolveResult.
  /// The solver keeps a reference to the last problem's skeleton and objectives until the next
  /// solve on another skeleton. Never throws.
  void Solve(const Problem& problem, const SolverOptions& options, SolveResult* result);

 private:
  struct Candidate {
    Eigen::VectorXd q;
    double cost = 0.0;
    LocalOutcome::Stop stop = LocalOutcome::Stop::kNumerical;
    std::string message;
  };
  void SolveImpl(const Problem& problem, const SolverOptions& options,
                 std::chrono::steady_clock::time_point t0, SolveResult* result);

  std::unique_ptr<LocalSolver> local_;
  std::unique_ptr<LocalSolver> fallback_;  // "default": nlopt for constrained problems
  bool is_default_ = false;
  // Scratch kept between solves so that the steady state allocates nothing (solver/solver.cc).
  std::unique_ptr<ProblemEvaluator> ev_;
  Candidate best_any_, candidate_;
  std::vector<Candidate> solved_;  // the first num_solved of a solve are its distinct solutions
  std::vector<int> order_;         // solved_ in the mode's order
  SolveResult probe_;
  LocalOutcome outcome_;
  Eigen::VectorXd x_raw_, x_seed_, x0_;
  std::vector<int> level_iterations_;
  RefinementWorkspace refine_ws_;  // the lower levels' refinement (solver/level_refinement.h)
  LevelRefinement refined_;
  Eigen::VectorXd x_refine_, q_level0_;
  std::vector<char> level_stationary_;
  std::string notes_;
  SolverOptions polish_;
  std::mt19937_64 rng_;  // the restarts' generator, reseeded by each solve that restarts
  friend std::unique_ptr<Solver> MakeSolver(const std::string& name);
};

/// Creates a solver by name (see above). Returns nullptr for an unknown name.
std::unique_ptr<Solver> MakeSolver(const std::string& name);

}  // namespace ikopt
