// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "solver/lm_solver.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "solver/small_dense.h"

namespace ikopt {
namespace {

// The largest residual count the m × m step takes on the small dense kernels (their fixed
// sizes go to 12).
constexpr int kSmallGram = 12;

// g = Jᵀr and the squared column norms h = diag(JᵀJ) (the normal matrix's diagonal, reused
// when it is formed), and the lower triangle of the free columns' normal matrix J_Fᵀ J_F: the
// two-lane dot products of small_dense.h, a template on the number of residuals M (0: run
// time) so that the dispatch on the length is made once per call, not once per product
// (callgrind, BM_SolveInto on Panda: ~520 → ~220 instructions per gradient).
// h == nullptr: g alone (h and its largest entry are then worked out by Diagonal when a step
// needs them).
template <int M>
void GradientN(const double* J, int m_rt, int k, const double* r, double* g, double* h,
               double* max_diag) {
  const int m = M > 0 ? M : m_rt;
  if (!h) {
    for (int a = 0; a < k; ++a) {
      g[a] = small_dense::Dot2N<M>(J + static_cast<Eigen::Index>(a) * m, r, m);
    }
    return;
  }
  double md = 0.0;
  for (int a = 0; a < k; ++a) {
    const double* ca = J + static_cast<Eigen::Index>(a) * m;
    g[a] = small_dense::Dot2N<M>(ca, r, m);
    h[a] = small_dense::Dot2N<M>(ca, ca, m);
    md = std::max(md, h[a]);
  }
  *max_diag = md;
}
template <int M>
void DiagonalN(const double* J, int m_rt, int k, double* h, double* max_diag) {
  const int m = M > 0 ? M : m_rt;
  double md = 0.0;
  for (int a = 0; a < k; ++a) {
    const double* ca = J + static_cast<Eigen::Index>(a) * m;
    h[a] = small_dense::Dot2N<M>(ca, ca, m);
    md = std::max(md, h[a]);
  }
  *max_diag = md;
}
template <int M>
void NormalLowerN(const double* J, int m_rt, const int* free_idx, int nf, small_dense::Square& A) {
  const int m = M > 0 ? M : m_rt;
  for (int a = 0; a < nf; ++a) {
    const double* ca = J + static_cast<Eigen::Index>(free_idx[a]) * m;
    for (int b = 0; b < a; ++b) {
      A[a][b] = small_dense::Dot2N<M>(ca, J + static_cast<Eigen::Index>(free_idx[b]) * m, m);
    }
  }
}

// The lower triangle of the m × m matrix J_F J_Fᵀ = Σ_a c_a c_aᵀ over the free columns c_a,
// one column at a time (each is contiguous), for the m × m form of the step.
template <int M>
void GramLowerN(const double* J, int m_rt, const int* free_idx, int nf, small_dense::Square& A) {
  if constexpr (M > 0) {
    // A fixed size: the sums in a local array, column j from row j rounded down to even (two
    // lanes), which the compiler keeps in registers; each entry's sum runs over a = 0 … nf−1 in
    // order, as below, so the bits are the same.
    double acc[M][M] = {};
    for (int a = 0; a < nf; ++a) {
      const double* c = J + static_cast<Eigen::Index>(free_idx[a]) * M;
      for (int j = 0; j < M; ++j) {
        for (int i = j & ~1; i < M; ++i) acc[j][i] += c[i] * c[j];
      }
    }
    for (int j = 0; j < M; ++j) {
      for (int i = j; i < M; ++i) A[i][j] = acc[j][i];
    }
    return;
  }
  const int m = M > 0 ? M : m_rt;
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j <= i; ++j) A[i][j] = 0.0;
  }
  for (int a = 0; a < nf; ++a) {
    const double* c = J + static_cast<Eigen::Index>(free_idx[a]) * m;
    for (int i = 0; i < m; ++i) {
      for (int j = 0; j <= i; ++j) A[i][j] += c[i] * c[j];
    }
  }
}

#define IKOPT_LM_DISPATCH_M(F, ...) \
  switch (m) {                      \
    case 3: return F<3>(__VA_ARGS__); \
    case 6: return F<6>(__VA_ARGS__); \
    default: return F<0>(__VA_ARGS__); \
  }

void Gradient(const Eigen::MatrixXd& J, const Eigen::VectorXd& r, Eigen::VectorXd* g,
              Eigen::VectorXd* h, double* max_diag) {
  const int k = static_cast<int>(J.cols());
  const int m = static_cast<int>(J.rows());
  g->resize(k);
  if (h) h->resize(k);
  IKOPT_LM_DISPATCH_M(GradientN, J.data(), m, k, r.data(), g->data(), h ? h->data() : nullptr,
                      max_diag)
}

void Diagonal(const Eigen::MatrixXd& J, Eigen::VectorXd* h, double* max_diag) {
  const int k = static_cast<int>(J.cols());
  const int m = static_cast<int>(J.rows());
  h->resize(k);
  IKOPT_LM_DISPATCH_M(DiagonalN, J.data(), m, k, h->data(), max_diag)
}

void NormalLower(const Eigen::MatrixXd& J, const int* free_idx, int nf, small_dense::Square& A) {
  const int m = static_cast<int>(J.rows());
  IKOPT_LM_DISPATCH_M(NormalLowerN, J.data(), m, free_idx, nf, A)
}

void GramLower(const Eigen::MatrixXd& J, const int* free_idx, int nf, small_dense::Square& A) {
  const int m = static_cast<int>(J.rows());
  IKOPT_LM_DISPATCH_M(GramLowerN, J.data(), m, free_idx, nf, A)
}
#undef IKOPT_LM_DISPATCH_M

}  // namespace

std::string LmSolver::Unsupported(const ProblemEvaluator& ev) const {
  if (!ev.problem().linear_constraints().empty()) {
    return "lm: linear constraints are not supported by the lean LM path; use --solver nlopt "
           "(or default, which routes constrained problems to nlopt)";
  }
  if (ev.num_hard_residuals() > 0) {
    return "lm: hard goals (nonlinear constraints) need --solver nlopt";
  }
  return "";
}

LocalOutcome LmSolver::Minimize(ProblemEvaluator& ev, const Eigen::VectorXd& x0,
                                const LocalBudget& budget) {
  LocalOutcome out;
  MinimizeInto(ev, x0, budget, &out);
  return out;
}

void LmSolver::MinimizeInto(ProblemEvaluator& ev, const Eigen::VectorXd& x0,
                            const LocalBudget& budget, LocalOutcome* out_ptr) {
  LocalOutcome& out = *out_ptr;
  out.stop = LocalOutcome::Stop::kStationary;
  out.iterations = 0;
  out.message.clear();
  const int k = ev.num_variables();
  const Eigen::VectorXd& lo = ev.lower();
  const Eigen::VectorXd& hi = ev.upper();
  const SolverOptions& opt = ev.options();
  const int eval_start = ev.evaluations();
  auto evals_left = [&] {
    return budget.max_evaluations <= 0 || ev.evaluations() - eval_start < budget.max_evaluations;
  };
  x_ = x0;  // out.x is set on every return below (a copy at the start was one more per attempt)
  // The goal test on the residual alone first: a start point that already meets the goals (a
  // solve at the goal, a tracking frame whose target has not moved) needs no Jacobian.
  // Measured (callgrind, solver_benchmark BM_SolveInto, Panda): at the goal 10.2k → 8.0k
  // instructions per solve; any other start pays its residual twice, ~0.8k (near 43.3k →
  // 44.2k, mid 144.8k → 146.0k). Testing every trial point this way too was measured and
  // dropped: near 43.7k, but mid 149.9k (most trials are accepted and need J).
  bool finite = ev.Evaluate(x_, &r_, nullptr);
  if (finite && (k == 0 || ev.GoalsMet(r_))) {
    out.stop = k == 0 ? LocalOutcome::Stop::kStationary : LocalOutcome::Stop::kGoalsMet;
    out.x = x_;
    return;
  }
  if (!finite || !ev.CompleteJacobian(x_, &r_, &J_)) {
    out.stop = LocalOutcome::Stop::kNumerical;
    out.x = x_;
    out.message = "lm: non-finite residual or Jacobian at the start point";
    return;
  }
  double cost = 0.5 * r_.squaredNorm();
  double max_diag = 0.0;
  Gradient(J_, r_, &g_, &h_, &max_diag);
  // Initial damping 0.1 · clamp(½|r|², 1e-6, 1) · max diag(JᵀJ). Far from the goal (½|r|² ≥ 1) it is
  // 0.1 · max diag, more cautious than the textbook 1e-3: measured on the TRAC-IK protocol
  // (mid-limit seed, 3 arms × 2000 targets) that halves the iterations from singular seeds
  // (UR5e's q = 0: first-attempt success 40% → 83%). Near the goal the damping shrinks with the
  // cost, as in Levenberg–Marquardt with μ ∝ |r|² (Yamashita & Fukushima), so a warm start takes
  // Gauss–Newton steps at once instead of spending its first iterations shrinking μ. Measured
  // (callgrind, Panda, solver_benchmark): near seeds 7.46 → 4.19 evaluations per solve, mid-limit
  // seeds 15.0 → 14.1; ikopt bench, 500 targets per chain: the same targets solved, 0–12 % fewer
  // instructions on Panda, UR5e, iiwa14 and the Atlas leg and arm. The floor keeps the first
  // system well conditioned (1e7 at worst) where J is rank-deficient and the cost tiny.
  double mu = 0.1 * std::clamp(cost, 1e-6, 1.0) * std::max(max_diag, 1e-12);
  double nu = 2.0;
  int stalls = 0;
  std::vector<int>& free_idx = free_idx_;  // [0, nf): the free variables of an iteration
  if (static_cast<int>(free_idx.size()) < k) free_idx.resize(k);
  const int m = static_cast<int>(r_.size());
  // h_ and max_diag belong to the current J: after an accepted step only g is formed, and they
  // are made when a step reads them (the k × k form, the damping cap of a rejected step). The
  // m × m form needs neither: measured (callgrind, BM_Solve/near on Panda) −0.2k instructions a
  // solve, the same bits.
  // Formed with g at once (one pass over J) where the step with every variable free would
  // take the k × k form on the small kernels (e.g. UR5e: 6 variables, 6 residuals): formed
  // apart, it cost UR5e +0.6 % instructions a solve.
  const bool diag_with_g = !(2 * m < k) && !(m < k && m <= kSmallGram) &&
                           k <= small_dense::kSmallDense;
  bool diag_fresh = true;
  auto fresh_diag = [&] {
    if (!diag_fresh) Diagonal(J_, &h_, &max_diag);
    diag_fresh = true;
  };
  // Buffers of the step's maps (below), grown only: sizes for any free set of this problem.
  const Eigen::Index n_sys = std::max(k, m);
  if (A_.size() < n_sys * n_sys) A_.resize(n_sys * n_sys);
  if (delta_.size() < k) delta_.resize(k);
  if (JF_.size() < static_cast<Eigen::Index>(m) * k) JF_.resize(static_cast<Eigen::Index>(m) * k);
  for (int it = 0; it < budget.max_iterations; ++it) {
    out.iterations = it + 1;
    // Not before the first step: the start point's evaluation has only just been made, and a
    // clock read costs ~22 ns (a near-seed Panda solve reads it about four times in 3 µs).
    if (it > 0 && budget.TimeUp()) {
      out.stop = LocalOutcome::Stop::kTime;
      out.x = x_;
      return;
    }
    // Active set and projected gradient; free_idx is indexed, not push_back'ed (measured,
    // callgrind: BM_Solve/near −0.5 %, mid −0.9 %, UR5e −3 %; a branch-free form of the test
    // was slower than these short-circuit ones).
    int nf = 0;
    double pg = 0.0;
    for (int i = 0; i < k; ++i) {
      const bool at_lo = x_[i] <= lo[i] && g_[i] > 0.0;
      const bool at_hi = x_[i] >= hi[i] && g_[i] < 0.0;
      if (!at_lo && !at_hi) {
        free_idx[nf++] = i;
        pg = std::max(pg, std::abs(g_[i]));
      }
    }
    if (pg <= opt.gradient_tolerance) {
      out.stop = LocalOutcome::Stop::kStationary;
      break;
    }
    // Step on the free variables: δ_F = −(J_Fᵀ J_F + μ I)⁻¹ J_Fᵀ r. With fewer residuals than
    // free variables the identical step is δ_F = −J_Fᵀ (J_F J_Fᵀ + μ I)⁻¹ r, an m × m system:
    // big skeletons with a few effector goals never form a k × k matrix.
    // The free set changes size from one iteration to the next: the system matrix, the step
    // and J_F are compact (column-major, leading dimension = their size, as a fresh matrix
    // would be) maps over buffers sized for the largest case, factorised in place, so a new
    // size allocates nothing.
    Eigen::Map<Eigen::VectorXd> delta(delta_.data(), nf);
    bool factored;
    if (2 * m < nf) {  // clearly fewer residuals: the m × m form
      Eigen::Map<Eigen::MatrixXd> JF(JF_.data(), m, nf);
      for (int a = 0; a < nf; ++a) JF.col(a) = J_.col(free_idx[a]);
      Eigen::Map<Eigen::MatrixXd> A(A_.data(), m, m);
      A.triangularView<Eigen::Lower>() = JF * JF.transpose();
      A.diagonal().array() += mu;
      Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(A);
      factored = llt.info() == Eigen::Success;
      if (factored) {
        y_ = r_;
        llt.solveInPlace(y_);
        delta.noalias() = -JF.transpose() * y_;
      }
    } else if (m < nf && m <= kSmallGram) {
      // Fewer residuals than free variables, a few: the m × m form on the small dense kernels
      // (an arm on a torso or a floating base, e.g. the Atlas arm's 10 free variables for a
      // pose's 6 residuals: a 6 × 6 system instead of 10 × 10). Measured (callgrind, `ikopt
      // bench`, 300 targets): Atlas arm 98.2k → 94.2k instructions a solve, Panda (7 free)
      // 104.1k → 103.6k; 10 000 targets per chain: the same solve rates (100 %), the largest
      // errors equal to 1e-15.
      small_dense::Square A;
      GramLower(J_, free_idx.data(), nf, A);
      double y[small_dense::kSmallDense];
      for (int i = 0; i < m; ++i) {
        A[i][i] += mu;
        y[i] = r_[i];
      }
      double dmin, dmax;
      factored = small_dense::Cholesky(A, m, &dmin, &dmax);
      if (factored) {
        small_dense::CholeskySolve(A, m, y);
        for (int a = 0; a < nf; ++a) {
          delta[a] = -small_dense::Dot2(J_.col(free_idx[a]).data(), y, m);
        }
      }
    } else if (nf <= small_dense::kSmallDense) {
      // Arms: the same system on the small dense kernels (solver/small_dense.h), about a third
      // of the instructions of Eigen's LLT at a run-time 7 × 7 size.
      small_dense::Square A;
      fresh_diag();
      NormalLower(J_, free_idx.data(), nf, A);
      for (int a = 0; a < nf; ++a) {
        A[a][a] = h_[free_idx[a]] + mu;
        delta[a] = -g_[free_idx[a]];
      }
      double dmin, dmax;
      factored = small_dense::Cholesky(A, nf, &dmin, &dmax);
      if (factored) small_dense::CholeskySolve(A, nf, delta.data());
    } else {
      Eigen::Map<Eigen::MatrixXd> A(A_.data(), nf, nf);
      for (int a = 0; a < nf; ++a) {
        const auto ca = J_.col(free_idx[a]);
        for (int b = 0; b <= a; ++b) A(a, b) = ca.dot(J_.col(free_idx[b]));
        A(a, a) += mu;
        delta[a] = -g_[free_idx[a]];
      }
      Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(A);  // in place; reads the lower triangle
      factored = llt.info() == Eigen::Success;
      if (factored) llt.solveInPlace(delta);
    }
    if (!factored || !delta.allFinite()) {
      mu *= nu;
      nu *= 2.0;
      continue;
    }
    // The trial point and |d|² in one loop over the free variables (d is 0 elsewhere); d itself
    // is formed only for a projected step, whose prediction needs J d.
    x_try_ = x_;
    bool projected = false;  // a bound cut the step
    double dn2 = 0.0;
    for (int a = 0; a < nf; ++a) {
      const int i = free_idx[a];
      const double v = x_[i] + delta[a];
      const double t = std::min(hi[i], std::max(lo[i], v));
      x_try_[i] = t;
      projected = projected || t != v;
      dn2 += (t - x_[i]) * (t - x_[i]);
    }
    if (std::sqrt(dn2) <= opt.step_tolerance * (x_.norm() + opt.step_tolerance)) {
      out.stop = LocalOutcome::Stop::kStationary;
      break;
    }
    if (!evals_left()) {
      out.stop = LocalOutcome::Stop::kIterations;
      break;
    }
    const bool finite = ev.Evaluate(x_try_, &r_try_, &J_try_);
    const double cost_try = finite ? 0.5 * r_try_.squaredNorm() : INFINITY;
    // Predicted reduction of the linear model: −(gᵀd + ½|J d|²). For the unprojected step
    // (H_FF + μI) δ = −g_F gives |J d|² = −gᵀδ − μ|δ|², so the prediction is ½(μ|δ|² − gᵀδ):
    // two positive terms, no J d product (~0.45k instructions an iteration on a 7-DOF arm)
    // and no cancellation. A projected step takes the product.
    double pred;
    if (projected) {
      d_ = x_try_ - x_;
      Jd_.noalias() = J_ * d_;
      pred = -(g_.dot(d_) + 0.5 * Jd_.squaredNorm());
    } else {
      double dd = 0.0, gd = 0.0;
      for (int a = 0; a < nf; ++a) {
        dd += delta[a] * delta[a];
        gd += g_[free_idx[a]] * delta[a];
      }
      pred = 0.5 * (mu * dd - gd);
    }
    const double rho = pred > 0.0 ? (cost - cost_try) / pred : -1.0;
    if (finite && cost_try < cost && rho > 0.0) {
      // Stall test: several accepted steps in a row that each remove less than a fraction of
      // the cost mean a local minimum with positive cost (goals unmet): give the attempt up
      // so that the driver restarts, instead of crawling into the minimum.
      stalls = (cost - cost_try) < opt.stall_ratio * cost ? stalls + 1 : 0;
      x_.swap(x_try_);
      r_.swap(r_try_);
      J_.swap(J_try_);
      cost = cost_try;
      if (ev.GoalsMet(r_)) {
        out.stop = LocalOutcome::Stop::kGoalsMet;
        out.x = x_;
        return;
      }
      Gradient(J_, r_, &g_, diag_with_g ? &h_ : nullptr, &max_diag);
      diag_fresh = diag_with_g;
      const double t = 2.0 * rho - 1.0;
      mu *= std::max(1.0 / 3.0, 1.0 - t * t * t);
      nu = 2.0;
      if (opt.stall_steps > 0 && stalls >= opt.stall_steps) {
        out.stop = LocalOutcome::Stop::kStationary;
        out.message = "lm: stalled at a local minimum";
        break;
      }
    } else {
      mu *= nu;
      nu *= 2.0;
      fresh_diag();
      if (mu > 1e12 * std::max(1.0, max_diag)) {
        out.stop = LocalOutcome::Stop::kStationary;
        break;
      }
    }
    if (it + 1 == budget.max_iterations) out.stop = LocalOutcome::Stop::kIterations;
  }
  if (budget.max_iterations == 0) out.stop = LocalOutcome::Stop::kIterations;
  out.x = x_;
}

}  // namespace ikopt
