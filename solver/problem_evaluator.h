// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// ProblemEvaluator: the compiled form of a Problem that every backend works on.
//
// Variables: x ∈ R^k are the free DOF (locked DOF, lower == upper, removed and held exactly);
// θ = Full(x) puts them back. Stacked residual of the soft terms:
//   r(x) = [√w₁ r₁(θ); √w₂ r₂(θ); …],   cost = ½|r|²  (= ½ G(θ)),   J = ∂r/∂x (m × k),
// one forward-kinematics pass per evaluation shared by all terms. Hard terms are evaluated
// separately (constraints for NLopt).
//
// Priority levels: the soft rows are ordered by level (levels numbered 0 … L−1 here, most
// important first; level_number() gives the user's number), each level's rows contiguous.
// set_active_levels(a) makes Evaluate, num_residuals and GoalsMet see only the rows of levels
// < a, so that any backend solves the levels above a as if the others did not exist (the
// restart attempts run with a = 1; the refinement of solver/level_refinement.h with a = L).
// With SolverOptions::priorities = kWeighted every term is at level 0 (L = 1).
//
// Jacobian storage. With locked DOF the terms write into an m × n scratch (n = every DOF) whose
// free columns make J. Only what the terms wrote is cleared and copied: the rows of a term
// with any pattern, and for a joint-space term (Objective::AppendRowDofs: row i has its one
// entry in column d_i — posture, smoothness, joint-limit avoidance) that entry alone, so that
// the one-entry-per-row block of a big figure's preferences costs O(rows), not O(rows × n),
// apart from zeroing its rows of J. The values are the same, bit for bit, as a dense scratch's.
//
// Thread-safety: one evaluator per thread (it owns a Kinematics workspace and scratch).
#pragma once

#include <Eigen/Core>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "solver/problem.h"
#include "solver/solve_result.h"
#include "solver/solver_options.h"

namespace ikopt {

/// True if a and b have the same size and the same bits (−0 and +0 differ, a NaN equals its
/// own bits): the test for "this θ was already evaluated".
inline bool SameBits(const Eigen::Ref<const Eigen::VectorXd>& a,
                     const Eigen::Ref<const Eigen::VectorXd>& b) {
  return a.size() == b.size() &&
         (a.size() == 0 ||
          std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<size_t>(a.size())) == 0);
}

class ProblemEvaluator {
 public:
  /// Compiles the problem. Never throws; check error() (names the field at fault) before use.
  /// Keeps a reference to the problem's skeleton (shared ownership) for its lifetime.
  ProblemEvaluator(const Problem& problem, const SolverOptions& options);

  /// True if Reset() can take `problem`: it is on the skeleton this evaluator was built for.
  bool CanReset(const Problem& problem) const { return &problem.skeleton() == skeleton_.get(); }
  /// Compiles another problem on the same skeleton (CanReset) as the constructor would, reusing
  /// this evaluator's storage: no heap allocation once the sizes fit those of an earlier problem
  /// (the solver's steady state). Resets the evaluation count.
  void Reset(const Problem& problem, const SolverOptions& options);

  const std::string& error() const { return error_; }
  const Problem& problem() const { return *problem_; }
  const SolverOptions& options() const { return *options_; }
  /// Points the evaluator (and so the local solver reading options()) at other options, e.g.
  /// the driver's final polish with the stall test off. `options` must outlive its use.
  void set_options(const SolverOptions& options) { options_ = &options; }
  const Skeleton& skeleton() const { return problem_->skeleton(); }

  int num_variables() const { return static_cast<int>(free_.size()); }
  /// Rows of the active levels (all levels unless set_active_levels said otherwise).
  int num_residuals() const { return level_begin_[active_levels_]; }
  /// Number of priority levels L ≥ 1 (a problem without soft terms has one, empty).
  int num_levels() const { return static_cast<int>(level_number_.size()); }
  /// The user's level number (Term::priority or the automatic one) of internal level l.
  int level_number(int l) const { return level_number_[l]; }
  /// First row of level l in the stacked residual; level_begin(L) is the total m.
  int level_begin(int l) const { return level_begin_[l]; }
  /// True if level l holds a goal term (not only preferences) with a non-zero weight.
  bool level_has_goals(int l) const { return level_goals_[l]; }
  /// Level l's sparsity when each of its terms declares one entry per row
  /// (Objective::AppendRowDofs: posture, smoothness) and no two rows share a DOF: the free
  /// column of each of its rows (row level_begin(l) + i at [i]; −1 for a locked DOF, whose row
  /// is zero), so that ∂r_l/∂x has at most one non-zero per row and per column. Empty when the
  /// level is not of that form, and for the one level of a problem without priorities.
  const std::vector<int>& level_row_columns(int l) const { return level_columns_[l]; }
  /// Evaluate only the levels < a (1 ≤ a ≤ L).
  void set_active_levels(int a) { active_levels_ = a; }
  int active_levels() const { return active_levels_; }
  /// True if every goal of level l is within tolerance in r (r holds at least that level's rows).
  bool LevelGoalsMet(const Eigen::VectorXd& r, int l) const;
  int num_hard_residuals() const { return m_hard_; }
  const Eigen::VectorXd& lower() const { return lower_; }  ///< bounds of x
  const Eigen::VectorXd& upper() const { return upper_; }
  const std::vector<int>& free_dofs() const { return free_; }

  /// θ from x (locked DOF at their value).
  Eigen::VectorXd Full(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  /// x from θ.
  Eigen::VectorXd Reduce(const Eigen::Ref<const Eigen::VectorXd>& q) const;
  /// The same into caller storage (resized only when its size differs). `q` / `x` must not
  /// alias the argument.
  void FullInto(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::VectorXd* q) const;
  void ReduceInto(const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::VectorXd* x) const;

  /// Stacked weighted residual r (size m) and, if J != nullptr, J (m × k). Returns false if a
  /// term produced a non-finite value (numerical failure). Counts one evaluation.
  bool Evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::VectorXd* r,
                Eigen::MatrixXd* J);
  /// The Jacobian that completes an evaluation at x made without it (Evaluate(x, r, nullptr)):
  /// r and J as Evaluate(x, r, J) returns them, counted as no further evaluation, and without a
  /// second forward-kinematics pass (the workspace holds θ(x)). For a backend that tests the
  /// goals at its start point before it pays for J (a seed that already meets them needs none).
  /// r is evaluated again with J, and that r is the one to go on with: an objective may compute
  /// its residual differently when J is asked (AutoDiffFrameGoal through Jets), in the last bits.
  bool CompleteJacobian(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::VectorXd* r,
                        Eigen::MatrixXd* J);
  /// Hard-term residuals c (size num_hard_residuals) and their Jacobian (× k).
  bool EvaluateHard(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::VectorXd* c,
                    Eigen::MatrixXd* Jc);
  /// True if every non-preference soft term of the active levels in the stacked residual r is
  /// within its tolerance (hard terms and linear constraints are checked by the driver).
  bool GoalsMet(const Eigen::VectorXd& r) const;
  /// Full report at θ: per-term residuals, costs, errors, satisfaction; constraint violation.
  void Report(const Eigen::VectorXd& q, SolveResult* result);
  /// True if θ satisfies every goal of the levels < `levels` (< 0: all levels), every hard term,
  /// bound and linear constraint. If report is given, it receives Report(q).
  bool Feasible(const Eigen::VectorXd& q, SolveResult* report = nullptr, int levels = -1);
  /// The test of Feasible on a report already made at θ (report = Report(q)).
  bool Satisfies(const Eigen::VectorXd& q, const SolveResult& report, int levels = -1) const;
  /// Internal level of problem term i (hard terms: 0).
  int term_level(int i) const { return term_level_[i]; }

  int evaluations() const { return evaluations_; }

 private:
  struct Compiled {
    const Term* term;
    int row;    // first row in r (soft) or c (hard)
    int size;
    double sqrt_w;
    double pos_tol, rot_tol;
    int level = 0;  // internal level (soft terms)
    int row_dofs = -1;  // soft terms with AppendRowDofs: the first of their d_i in row_dof_
    bool preference = false;  // the objective's is_preference()
  };
  bool Within(const Compiled& c, const Eigen::Ref<const Eigen::VectorXd>& r_unweighted) const;
  /// A soft goal's tolerance test on its error: position, rotation and the options' other.
  bool SoftWithin(const GoalError& e, double pos_tol, double rot_tol) const;
  /// Within() on an error already taken (e = ErrorOf(r_unweighted)).
  bool Within(const Term& t, double pos_tol, double rot_tol, const GoalError& e,
              const Eigen::Ref<const Eigen::VectorXd>& r_unweighted) const;
  /// Report(q) that also returns the bounds' and the linear constraints' violations at q, and
  /// Satisfies() on them: Feasible() measures each once.
  void ReportViolations(const Eigen::VectorXd& q, SolveResult* result, double* bounds_violation,
                        double* linear_violation);
  bool SatisfiesGiven(double bounds_violation, double linear_violation, const SolveResult& report,
                      int levels) const;
  /// q_work_[free_[k]] = x[k]: the evaluations' θ, whose locked entries Compile() set.
  void ScatterFree(const Eigen::Ref<const Eigen::VectorXd>& x);
  /// Evaluate without counting.
  bool EvaluateUncounted(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::VectorXd* r,
                         Eigen::MatrixXd* J);
  void Compile();
  /// kin_.Update(q), skipped when the workspace already holds θ = q (bit for bit): Report()
  /// after an evaluation at the same point (the driver's feasibility check and final report)
  /// does no second forward-kinematics pass. A pass that runs forgets r_plain_.
  void UpdateKinematics(const Eigen::Ref<const Eigen::VectorXd>& q);

  std::shared_ptr<const Skeleton> skeleton_;
  const Problem* problem_;
  const SolverOptions* options_;
  std::string error_;
  Kinematics kin_;
  bool kin_valid_ = false;       // kin_ holds the poses of kin_.q() over the active segments
  bool kin_restricted_ = false;  // kin_'s active set was restricted to kin_frames_
  std::vector<FrameId> kin_frames_;
  std::vector<Compiled> soft_, hard_;
  std::vector<int> free_;
  bool all_free_ = true;
  Eigen::VectorXd q_fixed_;  // θ with the locked DOF set
  Eigen::VectorXd lower_, upper_;
  int m_ = 0, m_hard_ = 0;
  std::vector<int> level_number_ = {0};  // user's number of each internal level
  std::vector<int> level_begin_ = {0, 0};  // first row of each level, plus m_
  std::vector<char> level_goals_ = {0};  // the level has a goal of positive weight
  std::vector<int> term_level_;    // internal level of each problem term
  int active_levels_ = 1;
  // Scratch m × n when some DOF are locked, zero between evaluations: each evaluation clears
  // what its terms wrote (the free columns as they are moved into J, then the locked ones), so
  // neither an evaluation nor the compile of a problem of the same shape clears it first.
  Eigen::MatrixXd J_full_;
  bool j_full_zero_ = true;  // J_full_ is zero (false while an evaluation is under way)
  std::vector<int> locked_;  // the locked DOF, ascending
  std::vector<int> kin_held_;  // the DOF kin_ was told are held (SetHeldDofs)
  std::vector<int> row_dof_;    // d_i of the soft terms with AppendRowDofs, term after term
  std::vector<std::vector<int>> level_columns_;  // level_row_columns(l)
  std::vector<char> dof_taken_;                  // scratch of Compile
  std::vector<int> column_of_;  // free column of each DOF, −1 if locked
  int evaluations_ = 0;
  // The unweighted residual of the soft terms of levels < plain_levels_ at θ = kin_.q(), rows
  // as in r, kept by an evaluation without J: the Report() at that θ (the driver's feasibility
  // check at a seed that meets the goals) takes those terms' residuals from it instead of
  // evaluating them again. The same bits: the same objective at the same poses, asked alike.
  // An evaluation with J keeps them too when every soft term's residual_independent_of_jacobian()
  // (plain_with_jacobian_): the report at the answer of a solve, whose last evaluation had J,
  // then evaluates no term again (callgrind, Panda: −0.3k instructions a near solve, −0.1k a
  // mid-limit one).
  Eigen::VectorXd r_plain_;
  int plain_levels_ = 0;
  bool plain_with_jacobian_ = false;
  mutable Eigen::VectorXd scratch_;  // unweighted residual of one term (GoalsMet)
  // Scratch kept so that Reset() and the evaluations allocate nothing in steady state.
  Eigen::VectorXd q_work_;          // θ of the current evaluation (locked entries: q_fixed_)
  Eigen::MatrixXd J_hard_full_;     // hard-term Jacobian over all DOF
  std::vector<int> number_;         // user's level number per problem term (Compile)
  std::vector<FrameId> frames_;     // frames the terms read (Compile)
  // The objective whose type() type_[i] holds (owned too, so that its address is not reused).
  std::vector<std::shared_ptr<const Objective>> type_of_;
  std::vector<std::string> type_;          // Objective::type() per problem term (Report)
};

}  // namespace ikopt
