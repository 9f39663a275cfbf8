// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "solver/jacobian_methods.h"

#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ikopt {

const char* JacobianMethodName(JacobianMethod method) {
  switch (method) {
    case JacobianMethod::kTranspose:
      return "jt";
    case JacobianMethod::kPseudoInverse:
      return "pinv";
    case JacobianMethod::kDampedLeastSquares:
      return "dls";
    case JacobianMethod::kAdaptiveDamping:
      return "dls-adaptive";
    case JacobianMethod::kSelectiveDamping:
      return "sdls";
  }
  return "unknown";
}

namespace {

void CheckPositive(double v, const char* field) {
  if (!std::isfinite(v) || !(v > 0.0)) {
    throw std::invalid_argument(std::string("jacobian_methods.") + field +
                                ": must be finite and > 0");
  }
}

// Buss's ClampMag on each 3-row block (the last block may be shorter).
void ClampBlocks(Eigen::VectorXd* e, double d_max) {
  for (int row = 0; row < e->size(); row += 3) {
    const int n = std::min<int>(3, static_cast<int>(e->size()) - row);
    const double norm = e->segment(row, n).norm();
    if (norm > d_max) e->segment(row, n) *= d_max / norm;
  }
}

// Scales v so that |v|∞ ≤ limit (ClampMaxAbs of Buss & Kim).
void ClampMaxAbs(Eigen::Ref<Eigen::VectorXd> v, double limit) {
  const double m = v.size() ? v.cwiseAbs().maxCoeff() : 0.0;
  if (m > limit) v *= limit / m;
}

}  // namespace

JacobianMethodSolver::JacobianMethodSolver(JacobianMethod method,
                                           const JacobianMethodOptions& options)
    : method_(method), options_(options) {
  CheckPositive(options.max_target_step, "max_target_step");
  CheckPositive(options.max_joint_step, "max_joint_step");
  CheckPositive(options.damping, "damping");
  CheckPositive(options.max_damping, "max_damping");
  CheckPositive(options.singular_region, "singular_region");
  CheckPositive(options.pinv_threshold, "pinv_threshold");
  if (!std::isfinite(options.null_space_gain) || options.null_space_gain < 0.0) {
    throw std::invalid_argument("jacobian_methods.null_space_gain: must be finite and >= 0");
  }
}

std::string JacobianMethodSolver::Unsupported(const ProblemEvaluator& ev) const {
  if (!ev.problem().linear_constraints().empty()) {
    return std::string(name()) +
           ": linear constraints are not supported by the Jacobian-method baselines; use "
           "--solver nlopt (or default)";
  }
  if (ev.num_hard_residuals() > 0) {
    return std::string(name()) + ": hard goals (nonlinear constraints) need --solver nlopt";
  }
  return "";
}

void JacobianMethodSolver::Step(const Eigen::VectorXd& x, const Eigen::VectorXd& x_rest) {
  const int m = static_cast<int>(J_.rows());
  const int k = static_cast<int>(J_.cols());
  dx_.setZero(k);
  switch (method_) {
    case JacobianMethod::kTranspose: {
      dx_.noalias() = J_.transpose() * e_;  // Jᵀe
      w_.noalias() = J_ * dx_;              // JJᵀe
      const double den = w_.squaredNorm();
      const double alpha = den > 0.0 ? e_.dot(w_) / den : 0.0;
      dx_ *= alpha;
      break;
    }
    case JacobianMethod::kDampedLeastSquares: {
      A_.noalias() = J_ * J_.transpose();
      A_.diagonal().array() += options_.damping * options_.damping;
      w_ = A_.ldlt().solve(e_);
      dx_.noalias() = J_.transpose() * w_;
      break;
    }
    case JacobianMethod::kPseudoInverse:
    case JacobianMethod::kAdaptiveDamping:
    case JacobianMethod::kSelectiveDamping: {
      const Eigen::BDCSVD<Eigen::MatrixXd> svd(J_, Eigen::ComputeThinU | Eigen::ComputeThinV);
      const Eigen::VectorXd& s = svd.singularValues();
      const Eigen::MatrixXd& U = svd.matrixU();
      const Eigen::MatrixXd& V = svd.matrixV();
      const int ns = static_cast<int>(s.size());
      const double s_max = ns ? s[0] : 0.0;
      if (!(s_max > 0.0)) break;
      if (method_ == JacobianMethod::kPseudoInverse) {
        const double cut = options_.pinv_threshold * s_max;
        for (int i = 0; i < ns; ++i) {
          if (s[i] > cut) dx_ += (U.col(i).dot(e_) / s[i]) * V.col(i);
        }
        if (options_.null_space_gain > 0.0) {
          // (I − J⁺J) z = z − Σ_{σᵢ>cut} vᵢ vᵢᵀ z.
          Eigen::VectorXd z = -options_.null_space_gain * (x - x_rest);
          for (int i = 0; i < ns; ++i) {
            if (s[i] > cut) z -= V.col(i).dot(z) * V.col(i);
          }
          dx_ += z;
        }
      } else if (method_ == JacobianMethod::kAdaptiveDamping) {
        // σ_min over the min(m, k) singular values: 0 for a rank-deficient square part.
        const double s_min = s[ns - 1];
        const double eps = options_.singular_region;
        const double lambda2 = s_min < eps ? options_.max_damping * options_.max_damping *
                                                 (1.0 - (s_min / eps) * (s_min / eps))
                                           : 0.0;
        for (int i = 0; i < ns; ++i) {
          const double den = s[i] * s[i] + lambda2;
          if (den > 1e-300 && s[i] > 1e-12 * s_max) {
            dx_ += (s[i] / den * U.col(i).dot(e_)) * V.col(i);
          }
        }
      } else {
        // SDLS. ρ_ℓj = |J_ℓ,j|: norm of the 3-row block ℓ of column j.
        const int blocks = (m + 2) / 3;
        Eigen::VectorXd rho_sum(k);  // Σ_ℓ ρ_ℓj per column j
        for (int j = 0; j < k; ++j) {
          double acc = 0.0;
          for (int b = 0; b < blocks; ++b) {
            const int row = 3 * b, n = std::min(3, m - row);
            acc += J_.col(j).segment(row, n).norm();
          }
          rho_sum[j] = acc;
        }
        const double gamma_max = options_.max_joint_step;
        Eigen::VectorXd phi(k);
        for (int i = 0; i < ns; ++i) {
          if (!(s[i] > 1e-12 * s_max)) continue;
          const double alpha = U.col(i).dot(e_);
          double N = 0.0;
          for (int b = 0; b < blocks; ++b) {
            const int row = 3 * b, n = std::min(3, m - row);
            N += U.col(i).segment(row, n).norm();
          }
          const double M = (V.col(i).cwiseAbs().dot(rho_sum)) / s[i];
          const double gamma = (M > 0.0 ? std::min(1.0, N / M) : 1.0) * gamma_max;
          phi = (alpha / s[i]) * V.col(i);
          ClampMaxAbs(phi, gamma);
          dx_ += phi;
        }
      }
      break;
    }
  }
}

LocalOutcome JacobianMethodSolver::Minimize(ProblemEvaluator& ev, const Eigen::VectorXd& x0,
                                            const LocalBudget& budget) {
  LocalOutcome out;
  const Eigen::VectorXd& lo = ev.lower();
  const Eigen::VectorXd& hi = ev.upper();
  const SolverOptions& opt = ev.options();
  const int k = ev.num_variables();
  const int eval_start = ev.evaluations();
  auto evals_left = [&] {
    return budget.max_evaluations <= 0 || ev.evaluations() - eval_start < budget.max_evaluations;
  };
  x_ = x0.cwiseMax(lo).cwiseMin(hi);
  out.x = x_;
  // Rest posture of the null-space term: the problem's seed, within the bounds.
  const Eigen::VectorXd x_rest =
      options_.null_space_gain > 0.0
          ? Eigen::VectorXd(ev.Reduce(ev.problem().seed()).cwiseMax(lo).cwiseMin(hi))
          : Eigen::VectorXd();
  if (!ev.Evaluate(x_, &r_, &J_)) {
    out.stop = LocalOutcome::Stop::kNumerical;
    out.message = name() + ": non-finite residual or Jacobian at the start point";
    return out;
  }
  if (k == 0) {
    out.stop = ev.GoalsMet(r_) ? LocalOutcome::Stop::kGoalsMet : LocalOutcome::Stop::kStationary;
    return out;
  }
  out.stop = LocalOutcome::Stop::kIterations;
  for (int it = 0;; ++it) {
    if (ev.GoalsMet(r_)) {
      out.stop = LocalOutcome::Stop::kGoalsMet;
      break;
    }
    if (it >= budget.max_iterations) {
      out.stop = LocalOutcome::Stop::kIterations;
      break;
    }
    if (budget.TimeUp()) {
      out.stop = LocalOutcome::Stop::kTime;
      break;
    }
    if (!evals_left()) {
      out.stop = LocalOutcome::Stop::kIterations;
      break;
    }
    e_ = -r_;
    if (method_ != JacobianMethod::kSelectiveDamping) ClampBlocks(&e_, options_.max_target_step);
    Step(x_, x_rest);
    if (method_ != JacobianMethod::kSelectiveDamping) ClampMaxAbs(dx_, options_.max_joint_step);
    if (!dx_.allFinite()) {
      out.stop = LocalOutcome::Stop::kNumerical;
      out.message = name() + ": non-finite step";
      break;
    }
    // The classic joint-limit handling: clamp after the step.
    x_new_ = (x_ + dx_).cwiseMax(lo).cwiseMin(hi);
    out.iterations = it + 1;
    const double moved = (x_new_ - x_).norm();
    if (moved <= opt.step_tolerance * (x_.norm() + opt.step_tolerance)) {
      out.stop = LocalOutcome::Stop::kStationary;
      break;
    }
    x_.swap(x_new_);
    if (!ev.Evaluate(x_, &r_, &J_)) {
      out.stop = LocalOutcome::Stop::kNumerical;
      out.message = name() + ": non-finite residual or Jacobian";
      break;
    }
  }
  out.x = x_;
  return out;
}

}  // namespace ikopt
