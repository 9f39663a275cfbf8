// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Point-Jacobian products for the goals: nᵀ ∂p/∂θ (scalar goals: plane, half-space, distance,
// support polygon) and M ∂p/∂θ (line, aim), added straight into the caller's Jacobian without
// a 3 × n temporary.
//
// Column j of a point p rigidly attached to frame F (world-aligned, as skeleton/kinematics.h):
//   revolute  (world axis a, world joint origin o):  nᵀ (a × (p − o))
//   prismatic (world axis a):                        nᵀ a
// Non-supporting columns are not touched; mimic followers add multiplier × their column to
// the leader's column, exactly as Kinematics::AddPointJacobian.
//
// Thread-safety: pure functions of a const Kinematics.
#pragma once

#include <Eigen/Core>

#include "skeleton/kinematics.h"

namespace ikopt {

/// A writable row of a Jacobian (any inner stride, so a row of a column-major matrix binds).
using JacobianRowRef = Eigen::Ref<Eigen::RowVectorXd, 0, Eigen::InnerStride<>>;

/// Adds scale · nᵀ ∂p_W/∂θ to the 1 × num_dofs row J_row, for a point rigidly attached to frame
/// `frame` currently at world position p_W (m); n is a world direction (not necessarily unit).
/// Precondition: kin was Update()d; J_row has num_dofs() columns (checked in debug).
void AddProjectedPointJacobian(const Kinematics& kin, FrameId frame, const Eigen::Vector3d& p_W,
                               const Eigen::Vector3d& n_W, JacobianRowRef J_row,
                               double scale = 1.0);

/// Adds M ∂p_W/∂θ to the 3 × num_dofs block J, for a point rigidly attached to `frame` at world
/// position p_W; M is any 3 × 3 matrix (e.g. the projector I − d dᵀ of a line goal).
void AddTransformedPointJacobian(const Kinematics& kin, FrameId frame, const Eigen::Vector3d& p_W,
                                 const Eigen::Matrix3d& M, Eigen::Ref<Eigen::MatrixXd> J);

/// Adds scale · nᵀ (∂p_A/∂θ − ∂p_B/∂θ) for two points on two frames (distance goals).
void AddProjectedRelativeJacobian(const Kinematics& kin, FrameId frame_a,
                                  const Eigen::Vector3d& p_WA, FrameId frame_b,
                                  const Eigen::Vector3d& p_WB, const Eigen::Vector3d& n_W,
                                  JacobianRowRef J_row, double scale = 1.0);

}  // namespace ikopt
