// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "constraints/joint_bounds.h"

#include <cmath>
#include <stdexcept>

namespace ikopt {

JointBounds::JointBounds(const Skeleton& skeleton)
    : lower_(skeleton.lower_limits()), upper_(skeleton.upper_limits()) {}

void JointBounds::Set(const Skeleton& skeleton, const std::string& dof, double lower,
                      double upper) {
  const int i = skeleton.GetDof(dof, "bounds");
  if (std::isnan(lower) || std::isnan(upper)) {
    throw std::invalid_argument("bounds of '" + dof + "': NaN");
  }
  if (lower > upper) {
    throw std::invalid_argument("bounds of '" + dof + "': lower " + std::to_string(lower) +
                                " > upper " + std::to_string(upper));
  }
  if (lower == upper && !std::isfinite(lower)) {
    throw std::invalid_argument("bounds of '" + dof + "': cannot lock at infinity");
  }
  lower_[i] = lower;
  upper_[i] = upper;
}

void JointBounds::Lock(const Skeleton& skeleton, const std::string& dof, double value) {
  if (!std::isfinite(value)) throw std::invalid_argument("lock of '" + dof + "': not finite");
  Set(skeleton, dof, value, value);
}

double JointBounds::Violation(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  double v = 0.0;
  for (int i = 0; i < q.size(); ++i) {
    v = std::max(v, std::max(lower_[i] - q[i], q[i] - upper_[i]));
  }
  return v;
}

Eigen::VectorXd JointBounds::Project(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  return q.cwiseMax(lower_).cwiseMin(upper_);
}

}  // namespace ikopt
