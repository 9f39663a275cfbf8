// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Shape: one convex collision primitive, described in its own frame S (SI units, metres).
//   sphere     radius r, centred at the origin of S
//   box        half extents (hx, hy, hz) along the axes of S, centred at the origin
//   cylinder   radius r, half length h along z of S, centred at the origin
//   capsule    radius r, segment from (0, 0, −h) to (0, 0, h) of S swept by a ball of radius r
//   convex     convex hull of points given in S (vertices and outward-wound triangles)
//   half_space {p_S : z ≤ 0}: everything below the xy plane of S (world obstacles only)
//
// Every shape but the half space is a compact convex set C = core ⊕ ball(inflation): spheres
// and capsules have a point / segment core and inflation r, the others inflation 0. Distance
// queries (collision/distance.h) run on the cores and subtract the inflations, which makes
// sphere- and capsule-swept shapes exact for GJK (no curved surface to converge on).
//
// Support function: Support(d) = argmax_{x ∈ C} dᵀx (in S, d need not be unit; d = 0 returns a
// point of C). CoreSupport(d) is the same for the core.
//
// Thread-safety: immutable after construction; hull data is shared between copies.
#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <string>
#include <vector>

namespace ikopt {

enum class ShapeType { kSphere, kBox, kCylinder, kCapsule, kConvex, kHalfSpace };

/// "sphere", "box", "cylinder", "capsule", "convex", "half_space".
const char* ShapeTypeName(ShapeType type);

/// Vertices (in S, m) and triangles (indices into vertices, counter-clockwise seen from outside)
/// of a convex polytope.
struct ConvexHullData {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> faces;
  /// For each vertex, the indices of its neighbours along hull edges (hill-climbing support).
  std::vector<std::vector<int>> neighbours;
  double volume = 0.0;  ///< m³
};

class Shape {
 public:
  /// Factories throw std::invalid_argument naming the field if a size is not finite and > 0.
  static Shape Sphere(double radius);
  /// `size` is the full edge lengths (URDF <box size>), not half extents.
  static Shape Box(const Eigen::Vector3d& size);
  /// `length` is the full length along z (URDF <cylinder length>).
  static Shape Cylinder(double radius, double length);
  /// `length` is the length of the core segment (the total extent is length + 2 r).
  static Shape Capsule(double radius, double length);
  /// Hull from computed data (collision/mesh_hull.h builds it). Throws if fewer than 4 vertices,
  /// a non-finite vertex or a zero volume.
  static Shape Convex(std::shared_ptr<const ConvexHullData> hull);
  /// The half space z ≤ 0 of its frame.
  static Shape HalfSpace();

  ShapeType type() const { return type_; }
  double radius() const { return radius_; }              ///< sphere, cylinder, capsule
  const Eigen::Vector3d& half_extents() const { return half_; }  ///< box
  double half_length() const { return half_length_; }    ///< cylinder, capsule
  const ConvexHullData* hull() const { return hull_.get(); }  ///< convex, else nullptr
  bool is_bounded() const { return type_ != ShapeType::kHalfSpace; }

  /// Radius of the inflation ball (sphere, capsule: r; else 0).
  double inflation() const;
  /// Support point of the core (see the header comment). Precondition: is_bounded().
  Eigen::Vector3d CoreSupport(const Eigen::Vector3d& d_S) const;
  /// The same, warm-started: for a convex hull, hill climbing over the edge graph starts at
  /// vertex *vertex_hint (if it is out of range, e.g. −1: from the best of 14 vertices
  /// precomputed at construction, the extremes along the axes and the cube diagonals) and *vertex_hint receives
  /// the index of the returned vertex; other shapes ignore the hint. Any start gives a maximiser
  /// of d_Sᵀx (a vertex without a better neighbour is a global maximiser on a convex polytope),
  /// so the support value never depends on the hint; only among tied vertices may the returned
  /// point differ. A caller that asks for nearby directions in a row (GJK, EPA) passes the
  /// previous answer's index and climbs a step or two instead of across the hull.
  Eigen::Vector3d CoreSupport(const Eigen::Vector3d& d_S, int* vertex_hint) const;
  /// Support point of the whole shape.
  Eigen::Vector3d Support(const Eigen::Vector3d& d_S) const;
  /// Radius of a ball about the origin of S that contains the shape (∞ for the half space).
  double BoundingRadius() const;
  /// One-line description, e.g. "box 0.1 x 0.2 x 0.3" or "convex 84 vertices".
  std::string Describe() const;

 private:
  ShapeType type_ = ShapeType::kSphere;
  double radius_ = 0.0;
  double half_length_ = 0.0;
  Eigen::Vector3d half_ = Eigen::Vector3d::Zero();
  std::shared_ptr<const ConvexHullData> hull_;
  // Convex: the hull vertex that maximises kStartDirections[k]ᵀx (a linear scan at
  // construction), one per direction; a cold hill climb starts from the best of them.
  static constexpr int kNumStarts = 14;
  std::array<int, kNumStarts> start_vertex_{};
};

}  // namespace ikopt
