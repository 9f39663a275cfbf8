// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Signed distance between two convex shapes (collision/shape.h) placed in the world W.
//
//   d > 0  the shapes are apart: d = min |p_A − p_B| over p_A ∈ A, p_B ∈ B (m);
//   d ≤ 0  they touch or overlap: −d is the penetration depth, the shortest translation of B
//          that makes the interiors disjoint.
// Witness points p_WA ∈ A, p_WB ∈ B and the unit normal n_W (from A towards B) always satisfy
//   p_WB − p_WA = d · n_W,
// and, where the witnesses are unique, ∂d = n_Wᵀ (δp_B − δp_A) for rigid motions of A and B
// that move the witness points (as points fixed in their bodies) by δp_A and δp_B. This is the
// gradient the collision goal (objectives/collision_goal.h) uses.
//
// Methods:
//   sphere–sphere, sphere–capsule, capsule–capsule   closed form (closest points of the point /
//                                                    segment cores, minus the radii)
//   sphere–box                                       closed form (clamp in the box frame;
//                                                    inside: nearest face)
//   anything–half_space                              closed form (support point along −n)
//   everything else                                  GJK on the cores (Gilbert–Johnson–Keerthi,
//                                                    with Ericson's closest-point-on-simplex
//                                                    routines), minus the inflation radii; when
//                                                    the cores overlap, EPA (expanding polytope)
//                                                    for depth, normal and witnesses.
// GJK and EPA are written here: FCL is a test-only dependency by design, and libccd has no
// distance query for separated shapes (intersection and penetration only);
// tests/collision_distance_test.cc checks this code against FCL.
// Accuracy: closed forms to rounding; GJK/EPA stop when the distance bound gap is below 1e-11 m
// (or after 128 iterations; cylinders converge linearly, typically to ~1e-10 m).
//
// Two half spaces have no finite distance: that pair throws std::invalid_argument.
// Thread-safety: pure functions.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "collision/shape.h"

namespace ikopt {

struct DistanceResult {
  double distance = 0.0;                            ///< signed, m
  Eigen::Vector3d p_WA = Eigen::Vector3d::Zero();   ///< witness on A, world, m
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();   ///< witness on B, world, m
  Eigen::Vector3d n_W = Eigen::Vector3d::UnitX();   ///< unit, from A towards B
};

/// Signed distance of shape a at pose X_WA and shape b at pose X_WB (closed form where one
/// exists, else GJK/EPA). Precondition: finite poses.
DistanceResult SignedDistance(const Shape& a, const Eigen::Isometry3d& X_WA, const Shape& b,
                              const Eigen::Isometry3d& X_WB);

/// The same query with an early stop for callers that only need distances below `cutoff` (m,
/// may be +∞): returns false, leaving *out untouched, only when the distance is proven ≥ cutoff
/// (GJK's lower bound (v·w)/|v| on the core distance, less the inflations, reached it before
/// convergence); otherwise writes exactly what SignedDistance returns and returns true (which
/// may also be a distance ≥ cutoff, from a closed form or a GJK that converged first).
bool SignedDistanceBelow(const Shape& a, const Eigen::Isometry3d& X_WA, const Shape& b,
                         const Eigen::Isometry3d& X_WB, double cutoff, DistanceResult* out);

/// The generic path (GJK on the cores, EPA if they overlap) for any two bounded shapes, even
/// where a closed form exists; tests use it to check one method against the other.
DistanceResult SignedDistanceGjk(const Shape& a, const Eigen::Isometry3d& X_WA, const Shape& b,
                                 const Eigen::Isometry3d& X_WB);

}  // namespace ikopt
