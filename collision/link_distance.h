// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Distances between links of a CollisionModel at the configuration of a Kinematics workspace:
// the minimum signed distance (collision/distance.h) over all shape pairs of the two links,
// with that pair's witnesses and normal (world, m). A link's shapes are in world at
// X_WS = X_WL(θ) X_LS.
//
// Thread-safety: pure functions of const inputs.
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "collision/collision_model.h"
#include "collision/distance.h"
#include "skeleton/kinematics.h"

namespace ikopt {

/// World poses of every shape of link entry `link` (order of LinkGeometry::shapes).
std::vector<Eigen::Isometry3d> ShapePoses(const CollisionModel& model, int link,
                                          const Kinematics& kin);

/// Minimum signed distance between link entries a and b (A is a, B is b). Precondition: kin
/// Update()d with both link frames active; both links have at least one shape.
DistanceResult LinkDistance(const CollisionModel& model, int a, int b, const Kinematics& kin);

/// The same minimum, for callers that only need it below `cutoff` (m, may be +∞): returns true
/// with *out equal to what LinkDistance returns when that distance is < cutoff, and false when
/// it is proven ≥ cutoff (then *out is unspecified). Shape pairs are skipped, exactly, when their bounding spheres
/// (PlacedShape::p_LC, bounding_radius) are at least the cutoff or the best distance so far apart
/// (such a pair cannot be strictly closer; ties keep the earlier pair, as the full scan does).
/// No allocation.
bool LinkDistanceBelow(const CollisionModel& model, int a, int b, const Kinematics& kin,
                       double cutoff, DistanceResult* out);

/// Minimum signed distance between link entry a and a shape at world pose X_WB.
DistanceResult LinkShapeDistance(const CollisionModel& model, int a, const Kinematics& kin,
                                 const Shape& b, const Eigen::Isometry3d& X_WB);

}  // namespace ikopt
