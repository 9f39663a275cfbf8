// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Input checks shared by the goal constructors: each throws std::invalid_argument naming the
// field (e.g. "position.target: not finite").
#pragma once

#include <Eigen/Core>
#include <string>

namespace ikopt::check {

/// Throws unless every entry of v is finite.
void Finite(const Eigen::Ref<const Eigen::MatrixXd>& v, const std::string& field);
/// Throws unless x is finite.
void Finite(double x, const std::string& field);
/// Throws unless x is finite and >= 0.
void NonNegative(double x, const std::string& field);
/// Throws unless x is finite and > 0.
void Positive(double x, const std::string& field);
/// Returns v / |v|; throws if v is not finite or has (near) zero length.
Eigen::Vector3d UnitVector(const Eigen::Vector3d& v, const std::string& field);
/// Throws unless R is a finite proper rotation matrix (orthonormal to 1e-6, det +1).
void Rotation(const Eigen::Matrix3d& R, const std::string& field);

}  // namespace ikopt::check

namespace ikopt {
class Skeleton;
struct FrameId;
/// Throws std::invalid_argument naming `field` unless `frame` is a frame of `skeleton`.
void CheckFrame(const Skeleton& skeleton, FrameId frame, const std::string& field);
}  // namespace ikopt
