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

/// Minimum signed distance between link entry a and a shape at world pose X_WB.
DistanceResult LinkShapeDistance(const CollisionModel& model, int a, const Kinematics& kin,
                                 const Shape& b, const Eigen::Isometry3d& X_WB);

}  // namespace ikopt
