// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// The gradient checker: compares an objective's analytic Jacobian with central finite
// differences of its residual, the same way for the built-in goals and for custom ones (a
// hand-written subclass or an objectives/autodiff_goal.h adapter).
//
// At θ, for each DOF j (h = options.step, in rad or m as the DOF):
//   J_fd(:, j) = (r(θ + h e_j) − r(θ − h e_j)) / 2h
//   max_relative_error = max_ij |J_ij − J_fd,ij| / max(1, max_ij |J_fd,ij|)
// (absolute below unit scale, relative above). The one-sided quotients (r(θ ± h e_j) − r(θ))/h
// are compared as well: where they disagree by more than options.kink_threshold (same scale)
// the residual has a kink or a near-singularity within h of θ, the central quotient is
// meaningless there, and column j is reported in `kinked_columns` and left out of the maximum.
// Structural checks: every residual entry is written and finite (r is pre-filled with NaN),
// the Jacobian is finite, and r is the same (to 1e-12, relative above unit scale) whether or
// not the Jacobian is asked for.
//
// Thread-safety: reentrant; uses its own Kinematics copies and never touches the caller's.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "objectives/objective.h"

namespace ikopt {

struct GradientCheckOptions {
  double step = 1e-6;            ///< finite-difference step h (rad or m)
  double kink_threshold = 1e-3;  ///< one-sided quotients further apart than this: a kink
};

struct GradientCheckResult {
  double max_relative_error = 0.0;  ///< over the columns that are not kinked (see above)
  int worst_row = -1, worst_col = -1;
  std::vector<int> kinked_columns;  ///< DOF where the residual is not smooth within ±h
  Eigen::VectorXd residual;         ///< r(θ)
  Eigen::MatrixXd analytic;         ///< J(θ), num_residuals × num_dofs
  Eigen::MatrixXd numeric;          ///< J_fd(θ)
  std::string problem;              ///< empty if the structural checks passed, else what failed
  /// True if the structural checks passed and max_relative_error <= tolerance.
  bool ok(double tolerance) const { return problem.empty() && max_relative_error <= tolerance; }
};

/// Checks `objective` at configuration q of `skeleton` (size num_dofs(), finite; throws
/// std::invalid_argument naming "q" otherwise).
GradientCheckResult CheckObjectiveJacobian(const Objective& objective, const Skeleton& skeleton,
                                           const Eigen::VectorXd& q,
                                           const GradientCheckOptions& options = {});
/// Checks at the configuration `kin` was last updated to (kin.q()); kin is not modified.
GradientCheckResult CheckObjectiveJacobian(const Objective& objective, const Kinematics& kin,
                                           const GradientCheckOptions& options = {});

}  // namespace ikopt
