// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// SupportPolygonGoal (balance): the ground projection of the centre of mass c (of the whole
// tree, or of the subtree rooted at a link) lies inside a convex support polygon, optionally
// with the centre of mass at a given height above the ground.
//
// Geometry (all in W): û is the unit "up" axis (default +z); the ground plane is ⟂ û at height
// h₀ = mean of û·v_k over the polygon vertices v_k (m). Vertices are projected onto that plane
// along û; they must form a convex polygon (either orientation; stored counter-clockwise about
// û). For edge k from v_k to v_{k+1}, n_k is its outward unit normal in the plane:
//   s_k = n_kᵀ (c(θ) − v_k)                  signed distance of c's projection outside edge k
//   r_k = max(0, s_k)  (m),  k = 0..K−1      one residual per edge, zero iff inside (or on) it
//   r_K = û·c(θ) − (h₀ + height)  (m)        only if a height target is given
//   J_k = n_kᵀ J_c if s_k > 0 else 0,  J_K = ûᵀ J_c, J_c the 3 × n centre-of-mass Jacobian.
// Since the polygon is convex, r = 0 iff the projection is inside the polygon. Documented
// kinks: the edges (s_k = 0). Use: keep a humanoid balanced over its feet; a mobile
// manipulator's centre of mass over its wheel base.
// ErrorOf: position = |r| (m).
//
// Thread-safety: immutable; Evaluate may run concurrently with distinct Kinematics.
#pragma once

#include <optional>
#include <vector>

#include "objectives/objective.h"

namespace ikopt {

class SupportPolygonGoal final : public Objective {
 public:
  /// polygon_W: ≥ 3 world points, in order around the polygon (either direction). root: the
  /// link whose subtree's centre of mass is used (nullopt: the whole tree). height: the centre
  /// of mass height above the ground plane (m), nullopt for none. Throws std::invalid_argument
  /// naming the field: "support_polygon.polygon" (< 3 points, NaN/Inf, repeated points, zero
  /// area, not convex, self-intersecting), "support_polygon.up" (zero length, NaN),
  /// "support_polygon.root" (unknown frame, not a link, or a subtree without mass),
  /// "support_polygon.height" (NaN/Inf).
  SupportPolygonGoal(const Skeleton& skeleton, const std::vector<Eigen::Vector3d>& polygon_W,
                     std::optional<FrameId> root = std::nullopt,
                     const Eigen::Vector3d& up_W = Eigen::Vector3d::UnitZ(),
                     std::optional<double> height = std::nullopt);

  std::string type() const override { return "support_polygon"; }
  int num_residuals() const override {
    return static_cast<int>(normals_.size()) + (height_ ? 1 : 0);
  }
  void Evaluate(const Kinematics& kin, Eigen::Ref<Eigen::VectorXd> r,
                Eigen::Ref<Eigen::MatrixXd>* J) const override;
  GoalError ErrorOf(const Eigen::Ref<const Eigen::VectorXd>& r) const override;
  /// The centre of mass reads every segment of the (sub)tree: no restricted FK pass.
  bool AppendFrames(std::vector<FrameId>* /*frames*/) const override { return false; }

  /// Signed distance (m) of the centre of mass projection outside the polygon: max_k s_k
  /// (negative inside). For tests and reports.
  double SignedDistance(const Kinematics& kin) const;
  /// Ground height h₀ (m along û).
  double ground_height() const { return h0_; }

 private:
  Eigen::Vector3d CenterOfMass(const Kinematics& kin) const;
  FrameId root_;
  Eigen::Vector3d up_;
  std::vector<Eigen::Vector3d> vertices_;  // projected onto the ground plane, counter-clockwise
  std::vector<Eigen::Vector3d> normals_;   // outward unit normals, ⟂ up
  double h0_ = 0.0;
  std::optional<double> height_;
};

}  // namespace ikopt
