// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Mesh files to convex collision shapes: assimp reads the file (STL, OBJ, DAE, ... — every
// mesh of the scene, with its node transforms), the vertices are scaled component-wise by
// `scale` (URDF <mesh scale>), and qhull (reentrant libqhull_r) computes their convex hull.
// A distance query on the hull is exact for the hull, and conservative for the mesh: the hull
// contains the mesh, so a distance ≥ margin on hulls implies ≥ margin on the original meshes.
//
// Errors (returned, never thrown) name the file: cannot be read, has no vertices, has a
// non-finite vertex, or spans zero volume (flat or degenerate).
//
// Thread-safety: each call uses its own assimp importer and qhull context; calls may run
// concurrently.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "collision/shape.h"
#include "common/expected.h"

namespace ikopt {

/// Convex hull of points (m, in the shape frame). `source` names the data in messages.
Expected<Shape> ConvexHullOfPoints(const std::vector<Eigen::Vector3d>& points,
                                   const std::string& source);

/// Loads a mesh file and returns the convex hull of its (scaled) vertices.
Expected<Shape> LoadMeshHull(const std::string& path,
                             const Eigen::Vector3d& scale = Eigen::Vector3d::Ones());

}  // namespace ikopt
