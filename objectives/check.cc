// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "objectives/check.h"

#include <Eigen/LU>
#include <cmath>
#include <stdexcept>

namespace ikopt::check {

void Finite(const Eigen::Ref<const Eigen::MatrixXd>& v, const std::string& field) {
  if (!v.allFinite()) throw std::invalid_argument(field + ": not finite (NaN or Inf)");
}

void Finite(double x, const std::string& field) {
  if (!std::isfinite(x)) throw std::invalid_argument(field + ": not finite (NaN or Inf)");
}

void NonNegative(double x, const std::string& field) {
  Finite(x, field);
  if (x < 0.0) throw std::invalid_argument(field + ": must be >= 0, got " + std::to_string(x));
}

void Positive(double x, const std::string& field) {
  Finite(x, field);
  if (!(x > 0.0)) throw std::invalid_argument(field + ": must be > 0, got " + std::to_string(x));
}

Eigen::Vector3d UnitVector(const Eigen::Vector3d& v, const std::string& field) {
  Finite(v, field);
  const double n = v.norm();
  if (!(n > 1e-12)) throw std::invalid_argument(field + ": zero-length vector");
  return v / n;
}

void Rotation(const Eigen::Matrix3d& R, const std::string& field) {
  Finite(R, field);
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 ||
      R.determinant() < 0.0) {
    throw std::invalid_argument(field + ": not a proper rotation matrix");
  }
}

}  // namespace ikopt::check
