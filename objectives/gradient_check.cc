// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "objectives/gradient_check.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace ikopt {

GradientCheckResult CheckObjectiveJacobian(const Objective& objective, const Skeleton& skeleton,
                                           const Eigen::VectorXd& q,
                                           const GradientCheckOptions& options) {
  if (q.size() != skeleton.num_dofs()) {
    throw std::invalid_argument("q: " + std::to_string(q.size()) + " values for " +
                                std::to_string(skeleton.num_dofs()) + " DOF");
  }
  if (!q.allFinite()) throw std::invalid_argument("q: not finite");
  Kinematics kin(skeleton);
  kin.Update(q);
  return CheckObjectiveJacobian(objective, kin, options);
}

GradientCheckResult CheckObjectiveJacobian(const Objective& objective, const Kinematics& kin_at_q,
                                           const GradientCheckOptions& options) {
  GradientCheckResult out;
  const Skeleton& sk = kin_at_q.skeleton();
  const int m = objective.num_residuals(), n = sk.num_dofs();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Eigen::VectorXd q = kin_at_q.q();
  auto fail = [&](const std::string& what) {
    if (out.problem.empty()) out.problem = what;
  };
  if (m < 0) {
    fail("num_residuals() < 0");
    return out;
  }

  // Residual and Jacobian at q; r pre-filled with NaN to catch entries left unwritten.
  out.residual = Eigen::VectorXd::Constant(m, nan);
  out.analytic = Eigen::MatrixXd::Zero(m, n);
  {
    Eigen::Ref<Eigen::MatrixXd> Jr(out.analytic);
    objective.Evaluate(kin_at_q, out.residual, &Jr);
  }
  if (!out.residual.allFinite()) fail("residual has unwritten or non-finite entries");
  if (!out.analytic.allFinite()) fail("Jacobian has non-finite entries");
  Eigen::VectorXd r_plain = Eigen::VectorXd::Constant(m, nan);
  objective.Evaluate(kin_at_q, r_plain, nullptr);
  // Equal up to rounding: a term may compute the value through another arithmetic path when
  // it also differentiates (e.g. Jets), but not a different function.
  const double r_scale = std::max(1.0, out.residual.cwiseAbs().maxCoeff());
  if (!((r_plain - out.residual).cwiseAbs().maxCoeff() <= 1e-12 * r_scale)) {
    fail("residual differs with and without the Jacobian");
  }

  Kinematics kin(kin_at_q);
  auto residual_at = [&](const Eigen::VectorXd& qq) {
    kin.Update(qq);
    Eigen::VectorXd r = Eigen::VectorXd::Constant(m, nan);
    objective.Evaluate(kin, r, nullptr);
    return r;
  };
  const double h = options.step;
  out.numeric.resize(m, n);
  Eigen::MatrixXd forward(m, n), backward(m, n);
  for (int j = 0; j < n; ++j) {
    Eigen::VectorXd qp = q, qm = q;
    qp[j] += h;
    qm[j] -= h;
    const Eigen::VectorXd rp = residual_at(qp), rm = residual_at(qm);
    out.numeric.col(j) = (rp - rm) / (2.0 * h);
    forward.col(j) = (rp - out.residual) / h;
    backward.col(j) = (out.residual - rm) / h;
  }
  if (!out.numeric.allFinite()) fail("residual is not finite near q");
  if (m == 0 || n == 0) return out;

  const double scale = std::max(1.0, out.numeric.cwiseAbs().maxCoeff());
  for (int j = 0; j < n; ++j) {
    if ((forward.col(j) - backward.col(j)).cwiseAbs().maxCoeff() > options.kink_threshold * scale) {
      out.kinked_columns.push_back(j);
      continue;
    }
    for (int i = 0; i < m; ++i) {
      const double e = std::abs(out.analytic(i, j) - out.numeric(i, j)) / scale;
      if (!(e <= out.max_relative_error)) {
        out.max_relative_error = e;
        out.worst_row = i;
        out.worst_col = j;
      }
    }
  }
  return out;
}

}  // namespace ikopt
