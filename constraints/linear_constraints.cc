// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "constraints/linear_constraints.h"

#include <cmath>
#include <set>
#include <stdexcept>

namespace ikopt {

double LinearConstraint::Value(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  double v = -rhs;
  for (size_t k = 0; k < dofs.size(); ++k) v += coeffs[k] * q[dofs[k]];
  return v;
}

double LinearConstraint::Violation(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  const double v = Value(q);
  return sense == Sense::kEqual ? std::abs(v) : std::max(0.0, v);
}

void LinearConstraints::Add(const Skeleton& skeleton, const std::string& name,
                            const std::vector<std::string>& dofs,
                            const std::vector<double>& coeffs, LinearConstraint::Sense sense,
                            double rhs) {
  const std::string where = "linear constraint '" + name + "'";
  if (dofs.empty()) throw std::invalid_argument(where + ": no joints");
  if (dofs.size() != coeffs.size()) {
    throw std::invalid_argument(where + ": " + std::to_string(dofs.size()) + " joints but " +
                                std::to_string(coeffs.size()) + " coefficients");
  }
  if (!std::isfinite(rhs)) throw std::invalid_argument(where + ".rhs: not finite");
  LinearConstraint c;
  c.name = name;
  c.sense = sense;
  c.rhs = rhs;
  std::set<int> seen;
  bool any_nonzero = false;
  for (size_t k = 0; k < dofs.size(); ++k) {
    const int i = skeleton.GetDof(dofs[k], where + ".joints");
    if (!seen.insert(i).second) {
      throw std::invalid_argument(where + ": joint '" + dofs[k] + "' named twice");
    }
    if (!std::isfinite(coeffs[k])) {
      throw std::invalid_argument(where + ".coefficients: not finite");
    }
    any_nonzero |= coeffs[k] != 0.0;
    c.dofs.push_back(i);
    c.coeffs.push_back(coeffs[k]);
  }
  if (!any_nonzero) throw std::invalid_argument(where + ": all coefficients are zero");
  constraints_.push_back(std::move(c));
}

bool LinearConstraints::has_inequalities() const {
  for (const auto& c : constraints_) {
    if (c.sense == LinearConstraint::Sense::kLessEqual) return true;
  }
  return false;
}

bool LinearConstraints::has_equalities() const {
  for (const auto& c : constraints_) {
    if (c.sense == LinearConstraint::Sense::kEqual) return true;
  }
  return false;
}

double LinearConstraints::MaxViolation(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  double v = 0.0;
  for (const auto& c : constraints_) v = std::max(v, c.Violation(q));
  return v;
}

}  // namespace ikopt
