// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "solver/ceres_solver.h"

#include <ceres/ceres.h>

#include <Eigen/LU>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <optional>
#include <vector>

namespace ikopt {
namespace {

// Initial trust region: LM's μ₀ = kLmInitialDamping · max diag(JᵀJ) (radius = 1/μ₀, as the
// lean LM's μ₀); dogleg's first step at most kDoglegInitialRadius (rad or m). Measured against
// Ceres's default 1e4 on the scaling study (docs/benchmarks.md).
constexpr double kLmInitialDamping = 0.1;
constexpr double kDoglegInitialRadius = 1.0;

using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Linear equalities A x = b over the free variables x, solved for one dependent variable per
// row: x_D = c − M x_I (D: pivots without finite bounds, I: every other variable).
struct Elimination {
  std::vector<int> independent;  // indices into x, ascending
  std::vector<int> dependent;    // indices into x, one per equality kept
  Eigen::MatrixXd M;             // |D| × |I|
  Eigen::VectorXd c;             // |D|
  bool empty() const { return dependent.empty(); }
};

// Builds the elimination of the problem's linear equalities; returns "" or why it is
// impossible. Inequalities are not looked at (Unsupported() rejects them first).
std::string AnalyseEqualities(const ProblemEvaluator& ev, const std::string& solver,
                              Elimination* out) {
  *out = Elimination();
  const Problem& problem = ev.problem();
  const int k = ev.num_variables();
  std::vector<int> reduced(problem.skeleton().num_dofs(), -1);
  for (int j = 0; j < k; ++j) reduced[ev.free_dofs()[j]] = j;

  std::vector<Eigen::VectorXd> rows;
  std::vector<double> rhs;
  std::vector<std::string> names;
  for (const LinearConstraint& lc : problem.linear_constraints().all()) {
    if (lc.sense != LinearConstraint::Sense::kEqual) continue;
    Eigen::VectorXd a = Eigen::VectorXd::Zero(k);
    double b = lc.rhs;
    for (size_t t = 0; t < lc.dofs.size(); ++t) {
      const int j = reduced[lc.dofs[t]];
      if (j >= 0) {
        a[j] += lc.coeffs[t];
      } else {
        b -= lc.coeffs[t] * problem.bounds().lower()[lc.dofs[t]];  // locked at its bound
      }
    }
    if (a.cwiseAbs().maxCoeff() == 0.0) {
      if (std::abs(b) <= ev.options().constraint_tolerance) continue;  // held by locked DOF
      return solver + ": linear constraint '" + lc.name +
             "' involves only locked joints and their values violate it";
    }
    rows.push_back(a);
    rhs.push_back(b);
    names.push_back(lc.name);
  }
  if (rows.empty()) return "";
  const int p = static_cast<int>(rows.size());
  Eigen::MatrixXd A(p, k);
  Eigen::VectorXd b(p);
  for (int i = 0; i < p; ++i) {
    A.row(i) = rows[i].transpose();
    b[i] = rhs[i];
  }
  std::vector<int> unbounded;
  for (int j = 0; j < k; ++j) {
    if (ev.lower()[j] == -std::numeric_limits<double>::infinity() &&
        ev.upper()[j] == std::numeric_limits<double>::infinity()) {
      unbounded.push_back(j);
    }
  }
  auto unsupported = [&] {
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "'" : ", '") + n + "'";
    return solver + ": the linear equalities " + list +
           " cannot be held by the Ceres manifold: each must be solvable (independently of "
           "the others) for a joint without finite limits, because the eliminated joints cannot "
           "keep bounds; use --solver nlopt (SLSQP holds equalities together with joint limits)";
  };
  if (static_cast<int>(unbounded.size()) < p) return unsupported();
  Eigen::MatrixXd A_U(p, unbounded.size());
  for (size_t t = 0; t < unbounded.size(); ++t) A_U.col(t) = A.col(unbounded[t]);
  Eigen::FullPivLU<Eigen::MatrixXd> lu(A_U);
  if (lu.rank() < p) return unsupported();
  std::vector<bool> is_dep(k, false);
  for (int i = 0; i < p; ++i) {
    const int j = unbounded[lu.permutationQ().indices()[i]];
    out->dependent.push_back(j);
    is_dep[j] = true;
  }
  for (int j = 0; j < k; ++j) {
    if (!is_dep[j]) out->independent.push_back(j);
  }
  Eigen::MatrixXd A_D(p, p), A_I(p, out->independent.size());
  for (int i = 0; i < p; ++i) A_D.col(i) = A.col(out->dependent[i]);
  for (size_t t = 0; t < out->independent.size(); ++t) A_I.col(t) = A.col(out->independent[t]);
  Eigen::FullPivLU<Eigen::MatrixXd> lu_d(A_D);
  if (lu_d.rank() < p) return unsupported();
  out->M = lu_d.solve(A_I);
  out->c = lu_d.solve(b);
  return "";
}

// x ∈ R^k on the affine subspace A x = b, tangent coordinates δ ∈ R^|I|:
//   Plus(x, δ):  x'_I = P_box(x_I + δ),  x'_D = c − M x'_I.
// Projecting x_I before recomputing x_D keeps the equalities exact where Ceres's own
// projection (applied after Plus) would break them; x_D has no finite bounds by construction.
class EliminationManifold final : public ceres::Manifold {
 public:
  EliminationManifold(Elimination e, Eigen::VectorXd lower, Eigen::VectorXd upper)
      : e_(std::move(e)), lower_(std::move(lower)), upper_(std::move(upper)) {
    k_ = static_cast<int>(lower_.size());
  }
  int AmbientSize() const override { return k_; }
  int TangentSize() const override { return static_cast<int>(e_.independent.size()); }

  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override {
    Eigen::VectorXd xi(e_.independent.size());
    for (size_t t = 0; t < e_.independent.size(); ++t) {
      const int j = e_.independent[t];
      xi[t] = std::min(upper_[j], std::max(lower_[j], x[j] + delta[t]));
      x_plus_delta[j] = xi[t];
    }
    Complete(xi, x_plus_delta);
    return true;
  }
  bool PlusJacobian(const double* /*x*/, double* jacobian) const override {
    Eigen::Map<RowMajorMatrix> Jp(jacobian, k_, TangentSize());
    Jp.setZero();
    for (size_t t = 0; t < e_.independent.size(); ++t) Jp(e_.independent[t], t) = 1.0;
    for (size_t i = 0; i < e_.dependent.size(); ++i) Jp.row(e_.dependent[i]) = -e_.M.row(i);
    return true;
  }
  bool Minus(const double* y, const double* x, double* y_minus_x) const override {
    for (size_t t = 0; t < e_.independent.size(); ++t) {
      y_minus_x[t] = y[e_.independent[t]] - x[e_.independent[t]];
    }
    return true;
  }
  bool MinusJacobian(const double* /*x*/, double* jacobian) const override {
    Eigen::Map<RowMajorMatrix> Jm(jacobian, TangentSize(), k_);
    Jm.setZero();
    for (size_t t = 0; t < e_.independent.size(); ++t) Jm(t, e_.independent[t]) = 1.0;
    return true;
  }

  /// Puts x (within the box) on the subspace: x_D from x_I.
  void Project(double* x) const {
    Eigen::VectorXd xi(e_.independent.size());
    for (size_t t = 0; t < e_.independent.size(); ++t) xi[t] = x[e_.independent[t]];
    Complete(xi, x);
  }

 private:
  void Complete(const Eigen::VectorXd& xi, double* x) const {
    const Eigen::VectorXd xd = e_.c - e_.M * xi;
    for (size_t i = 0; i < e_.dependent.size(); ++i) x[e_.dependent[i]] = xd[i];
  }
  Elimination e_;
  Eigen::VectorXd lower_, upper_;
  int k_ = 0;
};

// The stacked residual and Jacobian at the last point evaluated (one kinematics pass per
// distinct point, shared by every residual block), and the first point where the goals held.
class StackCache {
 public:
  void Reset(ProblemEvaluator* ev) {
    ev_ = ev;
    x_.resize(ev->num_variables());
    Invalidate();
  }
  void Invalidate() {
    valid_ = false;
    goals_met_ = false;
    evaluated_ = 0;
    start_ok_ = true;
  }
  bool At(const double* x) {
    const int k = static_cast<int>(x_.size());
    if (valid_ && std::equal(x, x + k, x_.data())) return ok_;
    std::copy(x, x + k, x_.data());
    ok_ = ev_->Evaluate(x_, &r_, &J_);
    valid_ = true;
    if (evaluated_++ == 0) start_ok_ = ok_;
    if (ok_ && !goals_met_ && ev_->GoalsMet(r_)) {
      goals_met_ = true;
      x_goal_ = x_;
    }
    return ok_;
  }
  const Eigen::VectorXd& r() const { return r_; }
  const Eigen::MatrixXd& J() const { return J_; }
  bool goals_met() const { return goals_met_; }
  /// False if the first point evaluated since Invalidate() (the start point) was not finite.
  bool start_ok() const { return start_ok_; }
  const Eigen::VectorXd& x_goal() const { return x_goal_; }

 private:
  ProblemEvaluator* ev_ = nullptr;
  Eigen::VectorXd x_, r_, x_goal_;
  Eigen::MatrixXd J_;
  bool valid_ = false, ok_ = false, goals_met_ = false, start_ok_ = true;
  int evaluated_ = 0;
};

// Rows [row, row + rows) of the stacked residual as one Ceres residual block over x.
class StackedCost final : public ceres::CostFunction {
 public:
  StackedCost(StackCache* cache, int k, int row, int rows)
      : cache_(cache), k_(k), row_(row), rows_(rows) {
    set_num_residuals(rows);
    mutable_parameter_block_sizes()->push_back(k);
  }
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    if (!cache_->At(parameters[0])) return false;
    Eigen::Map<Eigen::VectorXd>(residuals, rows_) = cache_->r().segment(row_, rows_);
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      Eigen::Map<RowMajorMatrix>(jacobians[0], rows_, k_) = cache_->J().middleRows(row_, rows_);
    }
    return true;
  }

 private:
  StackCache* cache_;
  int k_, row_, rows_;
};

// Stops Ceres when the goals are met, at the deadline, or when the evaluation budget is spent.
class StopCallback final : public ceres::IterationCallback {
 public:
  void Arm(const StackCache* cache, const ProblemEvaluator* ev, const LocalBudget* budget) {
    cache_ = cache;
    ev_ = ev;
    budget_ = budget;
    eval_start_ = ev->evaluations();
    reason_.reset();
    stalls_ = 0;
  }
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& summary) override {
    const SolverOptions& opt = ev_->options();
    if (summary.iteration > 0 && summary.step_is_successful) {
      // cost_change = cost before − cost after the accepted step.
      const double before = summary.cost + summary.cost_change;
      stalls_ = summary.cost_change < opt.stall_ratio * before ? stalls_ + 1 : 0;
    }
    if (cache_->goals_met()) {
      reason_ = LocalOutcome::Stop::kGoalsMet;
    } else if (opt.stall_steps > 0 && stalls_ >= opt.stall_steps) {
      reason_ = LocalOutcome::Stop::kStationary;
    } else if (budget_->TimeUp()) {
      reason_ = LocalOutcome::Stop::kTime;
    } else if (budget_->max_evaluations > 0 &&
               ev_->evaluations() - eval_start_ >= budget_->max_evaluations) {
      reason_ = LocalOutcome::Stop::kIterations;
    } else {
      return ceres::SOLVER_CONTINUE;
    }
    return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
  }
  const std::optional<LocalOutcome::Stop>& reason() const { return reason_; }

 private:
  const StackCache* cache_ = nullptr;
  const ProblemEvaluator* ev_ = nullptr;
  const LocalBudget* budget_ = nullptr;
  int eval_start_ = 0;
  int stalls_ = 0;
  std::optional<LocalOutcome::Stop> reason_;
};

}  // namespace

struct CeresSolver::Impl {
  const ProblemEvaluator* ev = nullptr;  // the evaluator Prepare() was called with
  std::string error;                     // why this problem cannot be built (Prepare)
  StackCache cache;
  StopCallback callback;
  std::vector<std::unique_ptr<StackedCost>> costs;
  std::unique_ptr<ceres::LossFunction> loss;
  std::unique_ptr<EliminationManifold> manifold;
  ceres::Solver::Options options;
  std::vector<double> x;  // the parameter block (address fixed while `problem` lives)
  int tangent_size = 0;
  // Declared last: destroyed first, before the objects it refers to.
  std::unique_ptr<ceres::Problem> problem;
};

CeresSolver::CeresSolver(bool dogleg) : dogleg_(dogleg), impl_(std::make_unique<Impl>()) {}
CeresSolver::~CeresSolver() = default;

std::string CeresSolver::Unsupported(const ProblemEvaluator& ev) const {
  if (ev.problem().linear_constraints().has_inequalities()) {
    return name() +
           ": linear inequality constraints are not supported by Ceres; use --solver "
           "nlopt (SLSQP)";
  }
  if (ev.num_hard_residuals() > 0) {
    return name() +
           ": hard goals (nonlinear constraints) are not supported by Ceres; use "
           "--solver nlopt (SLSQP)";
  }
  Elimination e;
  return AnalyseEqualities(ev, name(), &e);
}

void CeresSolver::Prepare(ProblemEvaluator& ev) {
  Impl& s = *impl_;
  s.problem.reset();
  s.costs.clear();
  s.loss.reset();
  s.manifold.reset();
  s.error.clear();
  s.ev = &ev;
  const int k = ev.num_variables();
  const int m = ev.num_residuals();
  s.x.assign(k, 0.0);
  s.cache.Reset(&ev);
  s.tangent_size = k;
  Elimination e;
  s.error = AnalyseEqualities(ev, name(), &e);
  if (!s.error.empty()) return;
  if (!e.empty()) {
    s.tangent_size = static_cast<int>(e.independent.size());
    s.manifold = std::make_unique<EliminationManifold>(std::move(e), ev.lower(), ev.upper());
  }
  if (k == 0 || m == 0 || s.tangent_size == 0) return;  // nothing for Ceres to do

  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  s.problem = std::make_unique<ceres::Problem>(po);
  double* x = s.x.data();
  const SolverOptions& opt = ev.options();
  if (opt.huber_loss > 0.0) {
    s.loss = std::make_unique<ceres::HuberLoss>(opt.huber_loss);
    int row = 0;
    for (const Term& t : ev.problem().terms()) {
      if (t.hard) continue;
      const int rows = t.objective->num_residuals();
      if (rows > 0) {
        s.costs.push_back(std::make_unique<StackedCost>(&s.cache, k, row, rows));
        s.problem->AddResidualBlock(s.costs.back().get(),
                                    t.objective->is_preference() ? nullptr : s.loss.get(), x);
      }
      row += rows;
    }
  } else {
    s.costs.push_back(std::make_unique<StackedCost>(&s.cache, k, 0, m));
    s.problem->AddResidualBlock(s.costs.back().get(), nullptr, x);
  }
  if (s.manifold) s.problem->SetManifold(x, s.manifold.get());
  for (int j = 0; j < k; ++j) {
    if (std::isfinite(ev.lower()[j])) s.problem->SetParameterLowerBound(x, j, ev.lower()[j]);
    if (std::isfinite(ev.upper()[j])) s.problem->SetParameterUpperBound(x, j, ev.upper()[j]);
  }

  ceres::Solver::Options& o = s.options;
  o = ceres::Solver::Options();
  o.minimizer_type = ceres::TRUST_REGION;
  o.trust_region_strategy_type =
      (dogleg_ || opt.dogleg) ? ceres::DOGLEG : ceres::LEVENBERG_MARQUARDT;
  o.linear_solver_type = ceres::DENSE_QR;
  o.num_threads = 1;
  o.logging_type = ceres::SILENT;
  o.minimizer_progress_to_stdout = false;
  // Relative cost decrease is no stop of ours (the goal test is); keep Ceres's test tiny so
  // it cannot end an attempt that is still making progress towards a tight tolerance.
  o.function_tolerance = 1e-16;
  o.gradient_tolerance = std::max(0.0, opt.gradient_tolerance);
  o.parameter_tolerance = std::max(0.0, opt.step_tolerance);
  o.callbacks = {&s.callback};
  // No projected line search after bounded trust-region steps: measured on Panda pose targets
  // from the mid-limit seed it tripled the evaluations per iteration (6.6 → 21 µs/iteration)
  // and solved fewer first attempts (119 vs 125 of 200).
  o.max_num_line_search_step_size_iterations = 0;
  // Levenberg damping (μ I), not Ceres's default Marquardt scaling D = diag(JᵀJ) (clamped to
  // [1e-6, 1e32], after Jacobi column scaling): every DOF is an angle or a length of the same
  // scale, and a DOF whose Jacobian column is nearly zero (a singular start such as a straight
  // chain) got almost no damping, hence huge rotations of that joint, rejected steps and the
  // crawl measured on the Y trees (docs/benchmarks.md, "Scaling study"). With D = I the LM
  // system is (JᵀJ + I/radius) δ = −g, and dogleg's trust region is |δ| ≤ radius (rad or m).
  o.jacobi_scaling = false;
  o.min_lm_diagonal = 1.0;
  o.max_lm_diagonal = 1.0;
  // Non-monotonic steps (Ceres's reference-cost test): a step that raises the cost a little
  // above the current one but stays below the recent reference is accepted. Measured on Atlas
  // with 5 pose goals (D = I, radius 1, 20 ms cap): 55 -> 93 % solved (LM), 73 -> 89 % (dogleg).
  o.use_nonmonotonic_steps = true;
  // Dogleg: a first step of at most 1 rad (LM: set per attempt from the start's Jacobian).
  o.initial_trust_region_radius = kDoglegInitialRadius;
}

LocalOutcome CeresSolver::Minimize(ProblemEvaluator& ev, const Eigen::VectorXd& x0,
                                   const LocalBudget& budget) {
  LocalOutcome out;
  out.x = x0;
  Impl& s = *impl_;
  try {
    if (s.ev != &ev) Prepare(ev);
    if (!s.error.empty()) return FailedAttempt(x0, s.error);
    const int k = ev.num_variables();
    std::copy(x0.data(), x0.data() + k, s.x.begin());
    if (s.manifold) s.manifold->Project(s.x.data());
    s.cache.Invalidate();
    if (!s.problem) {  // no variables, no residuals or no freedom left by the equalities
      return OutcomeAtStartPoint(ev, Eigen::Map<const Eigen::VectorXd>(s.x.data(), k), name());
    }
    s.callback.Arm(&s.cache, &ev, &budget);
    s.options.max_num_iterations = std::max(0, budget.max_iterations);
    s.options.max_solver_time_in_seconds = 1e9;
    if (budget.deadline) {
      const double left =
          std::chrono::duration<double>(*budget.deadline - std::chrono::steady_clock::now())
              .count();
      s.options.max_solver_time_in_seconds = std::max(0.0, left);
    }
    if (s.options.trust_region_strategy_type == ceres::LEVENBERG_MARQUARDT) {
      // μ₀ = τ max diag(JᵀJ) at the start point, as the lean LM: invariant to goal weights and
      // lengths. The evaluation is cached, so Ceres's own first evaluation costs nothing more.
      double max_diag = 0.0;
      if (s.cache.At(s.x.data()) && s.cache.J().size() > 0) {
        max_diag = s.cache.J().colwise().squaredNorm().maxCoeff();
      }
      s.options.initial_trust_region_radius = 1.0 / (kLmInitialDamping * std::max(max_diag, 1e-12));
    }
    ceres::Solver::Summary summary;
    ceres::Solve(s.options, s.problem.get(), &summary);
    // summary.iterations[0] is the evaluation at the start point, not a step.
    out.iterations = std::max(0, static_cast<int>(summary.iterations.size()) - 1);
    const Eigen::Map<const Eigen::VectorXd> x_final(s.x.data(), k);
    out.x = x_final;
    if (s.callback.reason()) {
      out.stop = *s.callback.reason();
      if (out.stop == LocalOutcome::Stop::kGoalsMet) out.x = s.cache.x_goal();
      if (out.stop == LocalOutcome::Stop::kStationary) out.message = name() + ": stalled";
    } else if (s.cache.goals_met()) {  // met at the last evaluation, after the last callback
      out.stop = LocalOutcome::Stop::kGoalsMet;
      out.x = s.cache.x_goal();
    } else {
      switch (summary.termination_type) {
        case ceres::CONVERGENCE:
        case ceres::USER_SUCCESS:
          out.stop = LocalOutcome::Stop::kStationary;
          break;
        case ceres::NO_CONVERGENCE:
          out.stop = budget.TimeUp() ? LocalOutcome::Stop::kTime : LocalOutcome::Stop::kIterations;
          break;
        case ceres::FAILURE:
        case ceres::USER_FAILURE:
          out.stop = LocalOutcome::Stop::kNumerical;
          break;
      }
      if (out.stop != LocalOutcome::Stop::kIterations) {
        out.message = name() + ": " + summary.message;
      }
      if (!s.cache.start_ok()) {
        out.stop = LocalOutcome::Stop::kNumerical;
        out.message = name() + ": non-finite residual or Jacobian at the start point";
      }
    }
    if (!out.x.allFinite()) {
      out.stop = LocalOutcome::Stop::kNumerical;
      out.message = name() + ": non-finite result (" + summary.message + ")";
      out.x = x0;
    }
    // Ceres keeps every point in the box (its projection, or the manifold's); this guards
    // only against round-off at a bound.
    out.x = out.x.cwiseMax(ev.lower()).cwiseMin(ev.upper());
  } catch (const std::exception& e) {
    return FailedAttempt(x0, name() + ": " + e.what());
  } catch (...) {
    return FailedAttempt(x0, name() + ": unknown exception");
  }
  return out;
}

}  // namespace ikopt
