// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Rotation-group helpers shared by the orientation goals.
//   Log(R) = φ = θ a ∈ R^3 with R = exp([φ]×), θ ∈ [0, π].
//   Right Jacobian inverse Jr⁻¹(φ): if R(t) = R exp([δ]×), then dφ = Jr⁻¹(φ) δ:
//     Jr⁻¹(φ) = I + ½[φ]× + (1/θ² − (1 + cos θ) / (2 θ sin θ)) [φ]×²,
//   series 1/12 + θ²/720 for θ → 0. Exact for θ < π; at θ = π the log is not differentiable
//   (the documented kink of the log-form goals) and the coefficient is capped.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ikopt::so3 {

/// Skew-symmetric matrix [v]× with [v]× w = v × w.
Eigen::Matrix3d Hat(const Eigen::Vector3d& v);
/// Rotation vector φ = Log(R), |φ| ∈ [0, π]. R must be a rotation matrix.
Eigen::Vector3d Log(const Eigen::Matrix3d& R);
/// Jr⁻¹(φ) as above.
Eigen::Matrix3d RightJacobianInverse(const Eigen::Vector3d& phi);
/// φ = Log(R) (the same bits as Log) and *Jr_inv = Jr⁻¹(φ), its coefficient from the
/// quaternion's half-angle cosine and sine instead of sin θ and cos θ (the same value up to
/// rounding, and finite at θ = π without the cap).
Eigen::Vector3d LogWithRightJacobianInverse(const Eigen::Matrix3d& R, Eigen::Matrix3d* Jr_inv);

}  // namespace ikopt::so3
