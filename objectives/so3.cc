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

namespace {

// φ = Log(R) from the unit quaternion (w, v) of R, w ≥ 0: θ = 2 atan2(|v|, w). *s = |v| =
// sin(θ/2), *w = cos(θ/2), *theta = θ.
Eigen::Vector3d LogParts(const Eigen::Matrix3d& R, double* s, double* w, double* theta) {
  Eigen::Quaterniond q(R);
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d v = q.vec();
  *s = v.norm();
  *w = q.w();
  if (*s < 1e-10) {  // θ ≈ 2|v|/w, exact to O(θ³)
    const Eigen::Vector3d phi = (2.0 / std::max(q.w(), 1e-300)) * v;
    *theta = phi.norm();
    return phi;
  }
  *theta = 2.0 * std::atan2(*s, q.w());
  return (*theta / *s) * v;
}

// I + ½ S + k S² with S = [φ]×, from S² = φφᵀ − |φ|² I (no 3 × 3 product).
Eigen::Matrix3d FromCoefficient(const Eigen::Vector3d& phi, double k) {
  Eigen::Matrix3d M = (k * phi) * phi.transpose();
  M.diagonal().array() += 1.0 - k * phi.squaredNorm();
  const Eigen::Vector3d h = 0.5 * phi;
  M(0, 1) -= h.z();
  M(0, 2) += h.y();
  M(1, 0) += h.z();
  M(1, 2) -= h.x();
  M(2, 0) -= h.y();
  M(2, 1) += h.x();
  return M;
}

}  // namespace

Eigen::Vector3d Log(const Eigen::Matrix3d& R) {
  double s, w, theta;
  return LogParts(R, &s, &w, &theta);
}

Eigen::Matrix3d RightJacobianInverse(const Eigen::Vector3d& phi) {
  const double theta = phi.norm();
  double k;
  if (theta < 1e-4) {
    k = 1.0 / 12.0 + theta * theta / 720.0;
  } else {
    const double s = std::sin(theta);
    // Near θ = π, sin θ → 0: cap to keep the Jacobian finite at the kink.
    const double safe_s = std::max(s, 1e-9);
    k = 1.0 / (theta * theta) - (1.0 + std::cos(theta)) / (2.0 * theta * safe_s);
  }
  return FromCoefficient(phi, k);
}

Eigen::Vector3d LogWithRightJacobianInverse(const Eigen::Matrix3d& R, Eigen::Matrix3d* Jr_inv) {
  double s, w, theta;
  const Eigen::Vector3d phi = LogParts(R, &s, &w, &theta);
  double k;
  if (theta < 1e-4) {
    k = 1.0 / 12.0 + theta * theta / 720.0;
  } else {
    // (1 + cos θ) / (2 θ sin θ) with cos θ = w² − s², sin θ = 2 s w, w² + s² = 1: w / (2 θ s),
    // finite up to θ = π (w = 0) and without the two trigonometric calls.
    k = 1.0 / (theta * theta) - w / (2.0 * theta * s);
  }
  *Jr_inv = FromCoefficient(phi, k);
  return phi;
}

}  // namespace ikopt::so3
