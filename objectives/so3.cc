// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "objectives/so3.h"

#include <algorithm>
#include <cmath>

namespace ikopt::so3 {

Eigen::Matrix3d Hat(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

Eigen::Vector3d Log(const Eigen::Matrix3d& R) {
  Eigen::Quaterniond q(R);
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d v = q.vec();
  const double s = v.norm();
  if (s < 1e-10) return (2.0 / std::max(q.w(), 1e-300)) * v;  // θ ≈ 2|v|/w, exact to O(θ³)
  const double theta = 2.0 * std::atan2(s, q.w());
  return (theta / s) * v;
}

Eigen::Matrix3d RightJacobianInverse(const Eigen::Vector3d& phi) {
  const double theta = phi.norm();
  const Eigen::Matrix3d S = Hat(phi);
  double k;
  if (theta < 1e-4) {
    k = 1.0 / 12.0 + theta * theta / 720.0;
  } else {
    const double s = std::sin(theta);
    // Near θ = π, sin θ → 0: cap to keep the Jacobian finite at the kink.
    const double safe_s = std::max(s, 1e-9);
    k = 1.0 / (theta * theta) - (1.0 + std::cos(theta)) / (2.0 * theta * safe_s);
  }
  return Eigen::Matrix3d::Identity() + 0.5 * S + k * S * S;
}

}  // namespace ikopt::so3
