// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// objectives/so3.h: the rotation vector against the angle-axis it came from, the right
// Jacobian inverse against central differences of Log, and LogWithRightJacobianInverse (the
// pose and orientation goals' path) against Log and RightJacobianInverse, from tiny angles to π.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "objectives/so3.h"

namespace ikopt {
namespace {

Eigen::Matrix3d Exp(const Eigen::Vector3d& phi) {
  const double theta = phi.norm();
  if (theta == 0.0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(theta, phi / theta).toRotationMatrix();
}

// Angles from 1e-9 rad to just below π, random axes.
std::vector<Eigen::Vector3d> TestVectors() {
  std::mt19937_64 rng(17);
  std::normal_distribution<double> gauss;
  std::vector<Eigen::Vector3d> out;
  for (double theta : {1e-9, 1e-6, 5e-5, 2e-4, 1e-2, 0.3, 1.0, 2.0, 3.0, 3.1, 3.14}) {
    for (int i = 0; i < 8; ++i) {
      const Eigen::Vector3d axis = Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng)).normalized();
      out.push_back(theta * axis);
    }
  }
  return out;
}

TEST(So3, LogInvertsExp) {
  for (const Eigen::Vector3d& phi : TestVectors()) {
    EXPECT_LT((so3::Log(Exp(phi)) - phi).norm(), 1e-12 * std::max(1.0, 1.0 / (M_PI - phi.norm())))
        << phi.transpose();
  }
}

TEST(So3, RightJacobianInverseMatchesCentralDifferencesOfLog) {
  // dφ = Jr⁻¹(φ) δ for R(δ) = Exp(φ) Exp(δ).
  const double h = 1e-6;
  for (const Eigen::Vector3d& phi : TestVectors()) {
    if (phi.norm() > 3.0) continue;  // the differences straddle the kink at π
    const Eigen::Matrix3d R = Exp(phi);
    Eigen::Matrix3d fd;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d e = h * Eigen::Vector3d::Unit(k);
      fd.col(k) = (so3::Log(R * Exp(e)) - so3::Log(R * Exp(-e))) / (2.0 * h);
    }
    EXPECT_LT((so3::RightJacobianInverse(phi) - fd).norm(), 1e-7) << phi.transpose();
    Eigen::Matrix3d Jr_inv;
    so3::LogWithRightJacobianInverse(R, &Jr_inv);
    EXPECT_LT((Jr_inv - fd).norm(), 1e-7) << phi.transpose();
  }
}

TEST(So3, LogWithRightJacobianInverseAgreesWithTheSeparateFunctions) {
  for (const Eigen::Vector3d& phi0 : TestVectors()) {
    const Eigen::Matrix3d R = Exp(phi0);
    Eigen::Matrix3d Jr_inv;
    const Eigen::Vector3d phi = so3::LogWithRightJacobianInverse(R, &Jr_inv);
    const Eigen::Vector3d log = so3::Log(R);
    EXPECT_EQ(phi, log) << "the same bits as Log, at |φ| = " << phi0.norm();
    ASSERT_TRUE(Jr_inv.allFinite());
    // The separate function's coefficient divides by sin θ (capped near π): compare where it
    // is well conditioned, relative to the size of the [φ]×² term.
    if (phi.norm() < 3.1) {
      EXPECT_LT((Jr_inv - so3::RightJacobianInverse(log)).norm(), 1e-9 * (1.0 + phi.squaredNorm()))
          << phi0.transpose();
    }
  }
}

TEST(So3, JacobianInverseStaysFiniteAndBoundedAtPi) {
  // At θ = π the coefficient is 1/π² (w = 0): no division by sin θ.
  const Eigen::Matrix3d R = Exp(Eigen::Vector3d(0.0, 0.0, M_PI));
  Eigen::Matrix3d Jr_inv;
  const Eigen::Vector3d phi = so3::LogWithRightJacobianInverse(R, &Jr_inv);
  EXPECT_NEAR(phi.norm(), M_PI, 1e-12);
  ASSERT_TRUE(Jr_inv.allFinite());
  EXPECT_LT(Jr_inv.norm(), 10.0);
}

}  // namespace
}  // namespace ikopt
