// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Kinematics: the caller-owned workspace of forward kinematics and Jacobians.
//
// Update(q) makes one pass over the segments in topological (pre-)order and stores the world
// pose of every segment (X_WS = X_WP * X_PJ * Motion(value)). Frame poses, point Jacobians and
// centre-of-mass Jacobians are then read from it on demand.
//
// Jacobian conventions: columns are the DOF of q (num_dofs()); rows of a frame Jacobian are
// [v; ω]: the linear velocity of the frame origin (or point) and the angular velocity of the
// frame, both measured and expressed in the world frame W. Column j of joint type:
//   revolute  (world axis a, world joint origin o):  [a × (p − o); a]
//   prismatic (world axis a):                        [a; 0]
// Columns of DOF that are not ancestors of the frame are zero; mimic followers add
// multiplier × their column to the leader's column.
//
// Thread-safety: a Kinematics object is scratch space for one thread; many Kinematics objects
// may share one Skeleton. The Skeleton must outlive the Kinematics built from it.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "skeleton/skeleton.h"

namespace ikopt {

class Kinematics {
 public:
  using Matrix3Xd = Eigen::Matrix<double, 3, Eigen::Dynamic>;
  using Matrix6Xd = Eigen::Matrix<double, 6, Eigen::Dynamic>;

  explicit Kinematics(const Skeleton& skeleton);

  const Skeleton& skeleton() const { return *skeleton_; }

  /// Forward kinematics at q (size num_dofs()). Precondition: q finite (checked in debug).
  void Update(const Eigen::Ref<const Eigen::VectorXd>& q);
  /// Restricts Update() to the segments that move the given frames (their ancestors); frames
  /// elsewhere in the tree then hold stale poses and must not be read (nor the centre of
  /// mass). An empty list restores the full pass.
  void SetActiveFrames(const std::vector<FrameId>& frames);
  /// Declares DOF whose values the caller means to keep from one Update() to the next (a
  /// solver's locked DOF, e.g. a floating base held in place). The segments that these DOF
  /// alone place (every DOF on their path from the root is declared) are then recomputed only
  /// when one of those values differs, bit for bit, from the last pass that computed them; the
  /// answers are the same bits either way. Empty (the default): every pass recomputes all.
  void SetHeldDofs(const std::vector<int>& dofs);
  /// Configuration of the last Update().
  const Eigen::VectorXd& q() const { return q_; }

  /// World pose of a frame X_WF (valid after Update()).
  Eigen::Isometry3d FramePose(FrameId frame) const;
  Eigen::Vector3d FramePosition(FrameId frame) const;
  Eigen::Matrix3d FrameRotation(FrameId frame) const;
  /// World position of point p_F given in frame F.
  Eigen::Vector3d PointPosition(FrameId frame, const Eigen::Vector3d& p_F) const;

  /// 6 × n Jacobian of frame F (rows: v of its origin, ω; world-aligned). J is resized.
  void FrameJacobian(FrameId frame, Eigen::MatrixXd* J) const;
  /// 3 × n Jacobian of the world position of point p_F fixed in frame F. J is resized.
  void PointJacobian(FrameId frame, const Eigen::Vector3d& p_F, Eigen::MatrixXd* J) const;
  /// 3 × n Jacobian of the frame's angular velocity (rows 3..5 of FrameJacobian). J is resized.
  void AngularJacobian(FrameId frame, Eigen::MatrixXd* J) const;

  /// Adds scale × d(world point)/dq to J (3 × n, not resized or zeroed), for a point rigidly
  /// attached to frame F and currently at world position p_W. The building block of every
  /// position-like goal; only supporting columns are touched.
  void AddPointJacobian(FrameId frame, const Eigen::Vector3d& p_W,
                        Eigen::Ref<Eigen::MatrixXd> J, double scale = 1.0) const;
  /// Adds the 6 × n frame Jacobian [d p/dq; ω] of a point rigidly attached to frame F, currently
  /// at world position p_W, to J in a single walk up the tree.
  void AddFrameJacobian(FrameId frame, const Eigen::Vector3d& p_W,
                        Eigen::Ref<Eigen::MatrixXd> J) const;
  /// The same with the angular rows premultiplied by a 3 × 3 matrix M: adds [d p/dq; M ω],
  /// one walk, no second pass over the columns (a pose goal's M = L J_r⁻¹ R_WEᵀ).
  void AddFrameJacobian(FrameId frame, const Eigen::Vector3d& p_W, const Eigen::Matrix3d& M,
                        Eigen::Ref<Eigen::MatrixXd> J) const;
  /// Adds scale × (angular Jacobian of frame F) to J (3 × n).
  void AddAngularJacobian(FrameId frame, Eigen::Ref<Eigen::MatrixXd> J, double scale = 1.0) const;
  /// Adds scale × d(R_WF v_F)/dq to J (3 × n) for a vector v_F fixed in frame F, i.e.
  /// ω × (R_WF v_F) per column: the derivative of a body-fixed direction.
  void AddDirectionJacobian(FrameId frame, const Eigen::Vector3d& v_W,
                            Eigen::Ref<Eigen::MatrixXd> J, double scale = 1.0) const;

  /// Centre of mass (world, m) of the whole tree, or of the subtree rooted at link `root`.
  /// Returns the root position if the (sub)tree has no mass.
  Eigen::Vector3d CenterOfMass() const;
  Eigen::Vector3d CenterOfMass(FrameId root) const;
  /// 3 × n Jacobian of the centre of mass (whole tree or subtree). J is resized. Zero if no mass.
  void CenterOfMassJacobian(Eigen::MatrixXd* J) const;
  void CenterOfMassJacobian(FrameId root, Eigen::MatrixXd* J) const;

  /// World pose of internal segment s (valid after Update()).
  const Eigen::Matrix3d& segment_rotation(int s) const { return R_WS_[s]; }
  const Eigen::Vector3d& segment_position(int s) const { return p_WS_[s]; }

 private:
  void ComputeMassSums() const;
  struct SegmentShape;
  static void FindQuarterTurns(const Eigen::Matrix3d& R, SegmentShape* shape);
  const Skeleton* skeleton_;
  Eigen::VectorXd q_;
  std::vector<Eigen::Matrix3d> R_WS_;
  std::vector<Eigen::Vector3d> p_WS_;
  std::vector<Eigen::Vector3d> axis_W_;  // world motion axis of each segment
  // Per-segment shortcuts computed once from the skeleton (not state).
  struct SegmentShape {
    bool identity_placement = false;  // R_PJ == I
    int axis = -1;                    // motion axis is ±e_axis, else -1
    int axis_a = -1, axis_b = -1;     // the two other axes, (axis + 1) % 3 and (axis + 2) % 3
    double axis_sign = 1.0;
    // R_PJ is a quarter-turn rotation (a signed permutation, each entry within 4 ulp of 0 or
    // ±1: URDF placements of rpy = ±π/2, π, whose cosines round to ~6e-17): column j of
    // R_PJ is sign[j] · e_perm[j], so Rp · R_PJ is Rp's columns permuted and signed, no
    // product. The rounding it drops is below 1e-15 rad.
    bool quarter_turns = false;
    int perm[3] = {0, 1, 2};
    double sign[3] = {1.0, 1.0, 1.0};
  };
  std::vector<SegmentShape> shape_;
  std::vector<int> active_;  // segments Update() computes, ascending (pre-order)
  // The active segments that rotate about a DOF, in active_'s order, and per Update() their
  // angles' sines and cosines, computed together before the chain is walked (SinCosMany).
  std::vector<int> rotating_;
  std::vector<double> angle_, sin_, cos_;
  std::vector<char> need_;   // scratch of SetActiveFrames (kept: no allocation when reset)
  // SetHeldDofs: the declared DOF (mask), the active segments they do not place alone
  // (moving_, with its rotating_moving_) and the DOF read by the active ones they do place
  // (held_read_) with those values at the last pass over all of active_ (held_q_).
  std::vector<char> held_, placed_;  // placed_: scratch of Plan()
  std::vector<int> moving_, rotating_moving_, held_read_;
  std::vector<double> held_q_;
  bool held_valid_ = false;  // held_q_ holds the values of a full pass
  void Plan();               // active_, rotating_ and the held-DOF lists from need_ / held_
  void Pass(const std::vector<int>& segments, const std::vector<int>& rotating);
  // Centre-of-mass sums per segment subtree (computed lazily, invalidated by Update()).
  mutable bool mass_sums_valid_ = false;
  mutable std::vector<Eigen::Vector3d> subtree_mc_;  // Σ m_k c_k over subtree
  mutable std::vector<double> subtree_m_;
};

}  // namespace ikopt
