// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Convex hull of 2-D points (Andrew's monotone chain, O(n log n)): the vertices in
// counter-clockwise order (about the axis x × y), without repeated or collinear points, starting
// from the lowest-x (then lowest-y) point. Repeated points (within 1e-9 after sorting) are
// dropped; a turn with a cross product ≤ 1e-12 counts as collinear. Fewer than 3 distinct points
// are returned as they are (sorted). Used to build the convex polygon SupportPolygonGoal needs from
// foot points. Units: whatever the points are in (m for support polygons). Thread-safety: pure
// function.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace ikopt {

std::vector<Eigen::Vector2d> ConvexHull(std::vector<Eigen::Vector2d> points);

}  // namespace ikopt
