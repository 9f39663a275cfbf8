// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Support polygons of a figure standing on its feet, for balance goals
// (objectives/support_polygon_goal.h keeps the centre of mass over such a polygon).
//
// A foot is a strip: the segment from its first to its last point (world frame W, m), widened
// by ±half_width on both sides in the ground plane (the plane orthogonal to the unit up axis û);
// a foot whose first and last points coincide (closer than 1e-6 m) is a square of side
// 2·half_width around that point. The support polygon is the convex hull (objectives/
// convex_hull.h) of every strip corner of the feet given, lifted to the mean height (along û) of
// all their points, counter-clockwise about û. Fewer than three hull vertices or an area below
// 1e-6 m² give no polygon (empty).
//
// Thread-safety: pure functions.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace ikopt {

/// One foot on the ground: its points (world frame, m; at least one) and the half width of its
/// strip (m).
struct Footprint {
  std::vector<Eigen::Vector3d> p_W;
  double half_width = 0.05;
};

/// The support polygon of `feet` (see the file comment); empty when there is no foot or the
/// hull is degenerate. `up_W` must be a unit vector (precondition, not checked).
std::vector<Eigen::Vector3d> FootprintSupportPolygon(const std::vector<Footprint>& feet,
                                                     const Eigen::Vector3d& up_W);

/// The smallest scale λ ≥ 1 (times a 5 % margin when it exceeds 1) by which `polygon` (convex,
/// counter-clockwise about `up_W`) must be scaled about its vertex mean so that the projection
/// of p_W onto the ground plane lies inside it: the largest over edges of
/// 1.05 · (n̂·(p − c)) / (n̂·(v − c)), n̂ the edge's outward normal in the ground plane.
double ScaleToContain(const std::vector<Eigen::Vector3d>& polygon, const Eigen::Vector3d& p_W,
                      const Eigen::Vector3d& up_W);

/// `polygon` scaled by λ about its vertex mean: c + λ (v − c).
std::vector<Eigen::Vector3d> ScalePolygon(std::vector<Eigen::Vector3d> polygon, double lambda);

}  // namespace ikopt
