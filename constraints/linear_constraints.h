// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Linear relations between joints:  Σ_k a_k θ_{i_k}  {=, ≤}  b   (units of the DOF involved).
// Use: a spine whose joints share a bend (θ1 − θ2 = 0), coupled fingers, user relations.
// Only backends that can hold them accept them (NLopt SLSQP; equalities also by Ceres and the
// lean LM through elimination, see solver/); others report a clear error, never a silent drop.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "skeleton/skeleton.h"

namespace ikopt {

struct LinearConstraint {
  enum class Sense { kEqual, kLessEqual };
  std::string name;
  std::vector<int> dofs;        ///< DOF indices
  std::vector<double> coeffs;   ///< one per DOF
  Sense sense = Sense::kEqual;
  double rhs = 0.0;
  /// a·θ − b (for ≤: positive means violated).
  double Value(const Eigen::Ref<const Eigen::VectorXd>& q) const;
  /// Violation: |a·θ − b| for =, max(0, a·θ − b) for ≤.
  double Violation(const Eigen::Ref<const Eigen::VectorXd>& q) const;
};

class LinearConstraints {
 public:
  /// Adds Σ coeffs[k] θ[dofs[k]] {=,≤} rhs over named joints/DOF. Throws std::invalid_argument
  /// naming the constraint on: unknown joint, sizes that differ, empty, non-finite values,
  /// all-zero coefficients, a DOF named twice.
  void Add(const Skeleton& skeleton, const std::string& name,
           const std::vector<std::string>& dofs, const std::vector<double>& coeffs,
           LinearConstraint::Sense sense, double rhs);
  const std::vector<LinearConstraint>& all() const { return constraints_; }
  bool empty() const { return constraints_.empty(); }
  bool has_inequalities() const;
  bool has_equalities() const;
  /// Largest violation over all constraints (0 if none).
  double MaxViolation(const Eigen::Ref<const Eigen::VectorXd>& q) const;

 private:
  std::vector<LinearConstraint> constraints_;
};

}  // namespace ikopt
