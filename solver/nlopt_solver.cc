// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "solver/nlopt_solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <nlopt.hpp>
#include <vector>

namespace ikopt {
namespace {

using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Returned for a point where a residual is not finite: large enough that every line search
// backs off, finite so that no algorithm trips over inf − inf.
constexpr double kNonFiniteValue = 1e200;
// Hard goals enter the NLP as |r_j| ≤ kHardMargin · tol_j, so that round-off at an active
// constraint still passes the driver's exact re-check |r_j| ≤ tol_j.
constexpr double kHardMargin = 0.999;

nlopt::algorithm ToNlopt(NloptAlgorithm a) {
  switch (a) {
    case NloptAlgorithm::kSlsqp:
      return nlopt::LD_SLSQP;
    case NloptAlgorithm::kLbfgs:
      return nlopt::LD_LBFGS;
    case NloptAlgorithm::kMma:
      return nlopt::LD_MMA;
    case NloptAlgorithm::kCcsaq:
      return nlopt::LD_CCSAQ;
  }
  return nlopt::LD_SLSQP;
}

std::string DefaultName(NloptAlgorithm a) {
  switch (a) {
    case NloptAlgorithm::kSlsqp:
      return "nlopt-slsqp";
    case NloptAlgorithm::kLbfgs:
      return "nlopt-lbfgs";
    case NloptAlgorithm::kMma:
      return "nlopt-mma";
    case NloptAlgorithm::kCcsaq:
      return "nlopt-ccsaq";
  }
  return "nlopt";
}

const char* ResultName(nlopt::result r) {
  switch (r) {
    case nlopt::FAILURE:
      return "failure";
    case nlopt::INVALID_ARGS:
      return "invalid arguments";
    case nlopt::OUT_OF_MEMORY:
      return "out of memory";
    case nlopt::ROUNDOFF_LIMITED:
      return "roundoff-limited";
    case nlopt::FORCED_STOP:
      return "forced stop";
    case nlopt::SUCCESS:
      return "success";
    case nlopt::STOPVAL_REACHED:
      return "stopval reached";
    case nlopt::FTOL_REACHED:
      return "ftol reached";
    case nlopt::XTOL_REACHED:
      return "xtol reached";
    case nlopt::MAXEVAL_REACHED:
      return "maxeval reached";
    case nlopt::MAXTIME_REACHED:
      return "maxtime reached";
    default:
      return "unknown result";
  }
}

// A linear constraint over locked joints only is decided by their values: "" if every such
// constraint holds, else which one is violated.
std::string LockedOnlyViolation(const ProblemEvaluator& ev, const std::string& solver) {
  const Problem& problem = ev.problem();
  for (const LinearConstraint& lc : problem.linear_constraints().all()) {
    bool any_free = false;
    double value = -lc.rhs;  // a·θ − b over the locked joints
    for (size_t t = 0; t < lc.dofs.size(); ++t) {
      if (lc.coeffs[t] == 0.0) continue;
      if (problem.bounds().is_locked(lc.dofs[t])) {
        value += lc.coeffs[t] * problem.bounds().lower()[lc.dofs[t]];
      } else {
        any_free = true;
      }
    }
    const double violation =
        lc.sense == LinearConstraint::Sense::kEqual ? std::abs(value) : std::max(0.0, value);
    if (!any_free && violation > ev.options().constraint_tolerance) {
      return solver + ": linear constraint '" + lc.name +
             "' involves only locked joints and their values violate it";
    }
  }
  return "";
}

}  // namespace

struct NloptSolver::Impl {
  const ProblemEvaluator* ev_key = nullptr;  // the evaluator Prepare() was called with
  ProblemEvaluator* ev = nullptr;
  std::string name;
  std::string error;  // why this problem cannot be built (Prepare)
  std::unique_ptr<nlopt::opt> opt;
  int k = 0;
  // Linear constraints over x (locked DOF folded into the right-hand sides).
  RowMajorMatrix A_eq, A_in;
  Eigen::VectorXd b_eq, b_in;
  Eigen::VectorXd hard_tol;  // per hard residual row
  double linear_tol = 0.0;
  // Scratch.
  Eigen::VectorXd r, c;
  Eigen::MatrixXd J, Jc;
  // Per attempt.
  int evals = 0;
  bool goals_met = false, start_nonfinite = false;
  Eigen::VectorXd x_goal;

  bool ConstraintsHeld(const Eigen::Ref<const Eigen::VectorXd>& x) {
    if (A_eq.rows() > 0 && (A_eq * x - b_eq).cwiseAbs().maxCoeff() > linear_tol) return false;
    if (A_in.rows() > 0 && (A_in * x - b_in).maxCoeff() > linear_tol) return false;
    if (hard_tol.size() > 0) {
      if (!ev->EvaluateHard(x, &c, nullptr)) return false;
      if ((c.cwiseAbs() - hard_tol).maxCoeff() > 0.0) return false;
    }
    return true;
  }

  static double Objective(unsigned n, const double* x, double* grad, void* data) {
    Impl& s = *static_cast<Impl*>(data);
    const Eigen::Map<const Eigen::VectorXd> xv(x, n);
    const bool first = s.evals == 0;
    ++s.evals;
    if (!s.ev->Evaluate(xv, &s.r, grad ? &s.J : nullptr)) {
      if (grad) Eigen::Map<Eigen::VectorXd>(grad, n).setZero();
      if (first) {
        s.start_nonfinite = true;
        s.opt->force_stop();
      }
      return kNonFiniteValue;
    }
    if (grad) Eigen::Map<Eigen::VectorXd>(grad, n).noalias() = 2.0 * (s.J.transpose() * s.r);
    if (!s.goals_met && s.ev->GoalsMet(s.r) && s.ConstraintsHeld(xv)) {
      s.goals_met = true;
      s.x_goal = xv;
      s.opt->force_stop();
    }
    return s.r.squaredNorm();
  }

  static void Equalities(unsigned m, double* result, unsigned n, const double* x, double* grad,
                         void* data) {
    Impl& s = *static_cast<Impl*>(data);
    const Eigen::Map<const Eigen::VectorXd> xv(x, n);
    Eigen::Map<Eigen::VectorXd>(result, m) = s.A_eq * xv - s.b_eq;
    if (grad) Eigen::Map<RowMajorMatrix>(grad, m, n) = s.A_eq;
  }

  // Rows: [A_in x − b_in; c − m·tol; −c − m·tol] ≤ 0 (c: hard residuals, m: kHardMargin).
  static void Inequalities(unsigned m, double* result, unsigned n, const double* x, double* grad,
                           void* data) {
    Impl& s = *static_cast<Impl*>(data);
    const Eigen::Map<const Eigen::VectorXd> xv(x, n);
    Eigen::Map<Eigen::VectorXd> res(result, m);
    const int p = static_cast<int>(s.A_in.rows());
    const int h = static_cast<int>(s.hard_tol.size());
    if (p > 0) res.head(p) = s.A_in * xv - s.b_in;
    Eigen::Map<RowMajorMatrix> G(grad, grad ? m : 0, grad ? n : 0);
    if (grad && p > 0) G.topRows(p) = s.A_in;
    if (h == 0) return;
    if (!s.ev->EvaluateHard(xv, &s.c, grad ? &s.Jc : nullptr)) {
      // A non-finite hard residual: report the constraint as badly violated, no slope.
      res.tail(2 * h).setConstant(kNonFiniteValue);
      if (grad) G.bottomRows(2 * h).setZero();
      return;
    }
    res.segment(p, h) = s.c - kHardMargin * s.hard_tol;
    res.segment(p + h, h) = -s.c - kHardMargin * s.hard_tol;
    if (grad) {
      G.middleRows(p, h) = s.Jc;
      G.middleRows(p + h, h) = -s.Jc;
    }
  }
};

NloptSolver::NloptSolver(NloptAlgorithm algorithm, std::string name)
    : algorithm_(algorithm),
      name_(name.empty() ? DefaultName(algorithm) : std::move(name)),
      impl_(std::make_unique<Impl>()) {}

NloptSolver::~NloptSolver() = default;

std::string NloptSolver::Unsupported(const ProblemEvaluator& ev) const {
  const LinearConstraints& lc = ev.problem().linear_constraints();
  const bool hard = ev.num_hard_residuals() > 0;
  switch (algorithm_) {
    case NloptAlgorithm::kSlsqp:
      return LockedOnlyViolation(ev, name_);
    case NloptAlgorithm::kLbfgs:
      if (!lc.empty()) {
        return name_ +
               ": L-BFGS takes bounds only, not linear constraints; use --solver nlopt "
               "(SLSQP)";
      }
      if (hard) {
        return name_ + ": L-BFGS takes bounds only, not hard goals; use --solver nlopt (SLSQP)";
      }
      return LockedOnlyViolation(ev, name_);
    case NloptAlgorithm::kMma:
    case NloptAlgorithm::kCcsaq:
      if (lc.has_equalities()) {
        return name_ + ": " + (algorithm_ == NloptAlgorithm::kMma ? "MMA" : "CCSAQ") +
               " takes inequality constraints only, not linear equalities; use --solver nlopt "
               "(SLSQP)";
      }
      if (hard) {
        // Measured: a hard Panda position goal (|r| ≤ 1e-7 as two-sided pairs, a near
        // equality) made MMA spend ~10 ms per evaluation in its dual subproblem and still
        // miss the goal after 9000 evaluations, where SLSQP needs ~170 evaluations (1 ms).
        return name_ + ": " + (algorithm_ == NloptAlgorithm::kMma ? "MMA" : "CCSAQ") +
               " does not converge on hard goals (their |r| <= tol pairs are near equalities); "
               "use --solver nlopt (SLSQP)";
      }
      return LockedOnlyViolation(ev, name_);
  }
  return "";
}

void NloptSolver::Prepare(ProblemEvaluator& ev) {
  Impl& s = *impl_;
  s.opt.reset();
  s.error.clear();
  s.ev_key = &ev;
  s.ev = &ev;
  s.name = name_;
  s.k = ev.num_variables();
  const int k = s.k;
  const Problem& problem = ev.problem();
  const SolverOptions& options = ev.options();
  s.linear_tol = options.constraint_tolerance;

  // Linear constraints in the reduced variables.
  std::vector<int> reduced(problem.skeleton().num_dofs(), -1);
  for (int j = 0; j < k; ++j) reduced[ev.free_dofs()[j]] = j;
  std::vector<Eigen::VectorXd> eq_rows, in_rows;
  std::vector<double> eq_rhs, in_rhs;
  for (const LinearConstraint& lc : problem.linear_constraints().all()) {
    Eigen::VectorXd a = Eigen::VectorXd::Zero(k);
    double b = lc.rhs;
    for (size_t t = 0; t < lc.dofs.size(); ++t) {
      const int j = reduced[lc.dofs[t]];
      if (j >= 0) {
        a[j] += lc.coeffs[t];
      } else {
        b -= lc.coeffs[t] * problem.bounds().lower()[lc.dofs[t]];
      }
    }
    const bool eq = lc.sense == LinearConstraint::Sense::kEqual;
    if (k == 0 || a.cwiseAbs().maxCoeff() == 0.0) {
      // Decided by the locked joints alone: nothing for NLopt, but it must hold.
      if ((eq ? std::abs(b) : -b) > options.constraint_tolerance) {
        s.error = name_ + ": linear constraint '" + lc.name +
                  "' involves only locked joints and their values violate it";
        return;
      }
      continue;
    }
    (eq ? eq_rows : in_rows).push_back(a);
    (eq ? eq_rhs : in_rhs).push_back(b);
  }
  auto stack = [k](const std::vector<Eigen::VectorXd>& rows, const std::vector<double>& rhs,
                   RowMajorMatrix* A, Eigen::VectorXd* b) {
    A->resize(rows.size(), k);
    b->resize(rows.size());
    for (size_t i = 0; i < rows.size(); ++i) {
      A->row(i) = rows[i].transpose();
      (*b)[i] = rhs[i];
    }
  };
  stack(eq_rows, eq_rhs, &s.A_eq, &s.b_eq);
  stack(in_rows, in_rhs, &s.A_in, &s.b_in);
  s.hard_tol.resize(ev.num_hard_residuals());
  int row = 0;
  for (const Term& t : problem.terms()) {
    if (!t.hard) continue;
    const int rows = t.objective->num_residuals();
    s.hard_tol.segment(row, rows).setConstant(t.hard_tolerance);
    row += rows;
  }
  if (k == 0) return;

  for (int j = 0; j < k; ++j) {
    if (!(ev.lower()[j] < ev.upper()[j])) {
      s.error = name_ + ": DOF '" + problem.skeleton().dof_name(ev.free_dofs()[j]) +
                "' reached NLopt with equal bounds (locked DOF must be removed)";
      return;
    }
  }
  try {
    s.opt = std::make_unique<nlopt::opt>(ToNlopt(algorithm_), static_cast<unsigned>(k));
    std::vector<double> lo(ev.lower().data(), ev.lower().data() + k);
    std::vector<double> hi(ev.upper().data(), ev.upper().data() + k);
    s.opt->set_lower_bounds(lo);
    s.opt->set_upper_bounds(hi);
    s.opt->set_min_objective(&Impl::Objective, &s);
    if (s.A_eq.rows() > 0) {
      s.opt->add_equality_mconstraint(&Impl::Equalities, &s,
                                      std::vector<double>(s.A_eq.rows(), 0.5 * s.linear_tol));
    }
    const int n_in = static_cast<int>(s.A_in.rows() + 2 * s.hard_tol.size());
    if (n_in > 0) {
      std::vector<double> tol(n_in, 0.5 * s.linear_tol);
      for (int i = 0; i < s.hard_tol.size(); ++i) {
        tol[s.A_in.rows() + i] = tol[s.A_in.rows() + s.hard_tol.size() + i] = 1e-3 * s.hard_tol[i];
      }
      s.opt->add_inequality_mconstraint(&Impl::Inequalities, &s, tol);
    }
    // The goal test is the stop we want; NLopt's own tests end attempts that stall.
    s.opt->set_ftol_rel(1e-15);
    s.opt->set_xtol_rel(std::max(0.0, options.step_tolerance));
  } catch (const std::exception& e) {
    s.opt.reset();
    s.error = name_ + ": cannot set up NLopt: " + e.what();
  }
}

LocalOutcome NloptSolver::Minimize(ProblemEvaluator& ev, const Eigen::VectorXd& x0,
                                   const LocalBudget& budget) {
  LocalOutcome out;
  out.x = x0;
  Impl& s = *impl_;
  try {
    if (s.ev_key != &ev) Prepare(ev);
    if (!s.error.empty()) return FailedAttempt(x0, s.error);
    if (s.k == 0) {
      out = OutcomeAtStartPoint(ev, x0, name_);
      if (out.stop == LocalOutcome::Stop::kGoalsMet && !s.ConstraintsHeld(x0)) {
        out.stop = LocalOutcome::Stop::kStationary;
      }
      return out;
    }
    int maxeval = budget.max_iterations;
    if (budget.max_evaluations > 0) maxeval = std::min(maxeval, budget.max_evaluations);
    if (maxeval <= 0) {  // NLopt reads maxeval <= 0 as "no limit"
      out.stop = LocalOutcome::Stop::kIterations;
      return out;
    }
    double maxtime = 0.0;
    if (budget.deadline) {
      maxtime = std::chrono::duration<double>(*budget.deadline - std::chrono::steady_clock::now())
                    .count();
      if (maxtime <= 0.0) {
        out.stop = LocalOutcome::Stop::kTime;
        return out;
      }
    }
    s.opt->set_maxeval(maxeval);
    s.opt->set_maxtime(maxtime);
    s.evals = 0;
    s.goals_met = false;
    s.start_nonfinite = false;
    std::vector<double> x(x0.data(), x0.data() + s.k);
    double f = 0.0;
    std::string reason;
    try {
      const nlopt::result res = s.opt->optimize(x, f);
      reason = ResultName(res);
      switch (res) {
        case nlopt::MAXEVAL_REACHED:
          out.stop = LocalOutcome::Stop::kIterations;
          break;
        case nlopt::MAXTIME_REACHED:
          out.stop = LocalOutcome::Stop::kTime;
          break;
        default:
          out.stop = LocalOutcome::Stop::kStationary;
          break;
      }
    } catch (const nlopt::forced_stop&) {
      reason = "forced stop";
      out.stop = LocalOutcome::Stop::kNumerical;
    } catch (const nlopt::roundoff_limited&) {
      reason = "roundoff-limited";
      out.stop = LocalOutcome::Stop::kStationary;
    } catch (const std::exception& e) {
      reason = e.what();
      out.stop = LocalOutcome::Stop::kNumerical;
    }
    out.iterations = s.evals;
    out.x = Eigen::Map<const Eigen::VectorXd>(x.data(), s.k);
    if (s.goals_met) {
      out.stop = LocalOutcome::Stop::kGoalsMet;
      out.x = s.x_goal;
      return out;
    }
    if (s.start_nonfinite) {
      out.stop = LocalOutcome::Stop::kNumerical;
      out.message = name_ + ": non-finite residual at the start point";
      out.x = x0;
      return out;
    }
    if (!out.x.allFinite()) {
      out.stop = LocalOutcome::Stop::kNumerical;
      out.message = name_ + ": non-finite result (" + reason + ")";
      out.x = x0;
      return out;
    }
    if (out.stop == LocalOutcome::Stop::kNumerical && !reason.empty() && reason != "forced stop") {
      // NLopt gave up (e.g. SLSQP's "more than 3n iterations in LSQ subproblem") at a finite
      // point: let the driver judge that point like any other stationary point.
      out.stop = LocalOutcome::Stop::kStationary;
    }
    out.message = name_ + ": " + reason;
    // NLopt keeps iterates in the box; this guards against round-off at a bound only.
    out.x = out.x.cwiseMax(ev.lower()).cwiseMin(ev.upper());
  } catch (const std::exception& e) {
    return FailedAttempt(x0, name_ + ": " + e.what());
  } catch (...) {
    return FailedAttempt(x0, name_ + ": unknown exception");
  }
  return out;
}

}  // namespace ikopt
