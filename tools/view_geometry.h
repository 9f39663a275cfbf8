// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// What the 3D viewer draws on each link of a URDF (tools/view_scene.h SHAPE objects): the
// link's <visual> elements; for a link whose visuals are absent or whose visual meshes resolve
// nowhere, its <collision> elements. Boxes, spheres and cylinders as given; meshes (STL, OBJ,
// DAE, ... through assimp) as their triangles, scaled by <mesh scale>, resolved as the collision
// loader does (io/collision_loader.h ResolveMeshPath: package://, file://, relative paths).
// A mesh found nowhere is skipped (the link then has its bones only) and counted.
//
// Thread-safety: reentrant (the urdfdom parse holds io's parse mutex).
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/expected.h"

namespace ikopt::cli {

struct LinkGeometryJson {
  std::map<std::string, nlohmann::json> shapes;  ///< link name -> array of SHAPE
  int meshes_loaded = 0;
  std::vector<std::string> missing;  ///< mesh file names that resolved nowhere (or failed)
  int triangles = 0;
};

/// The link geometry of URDF text `xml`; relative mesh paths resolve against `base_dir`.
/// Errors: the text is not a valid URDF.
Expected<LinkGeometryJson> UrdfLinkGeometry(const std::string& xml, const std::string& source,
                                            const std::string& base_dir,
                                            const std::vector<std::string>& package_paths);

}  // namespace ikopt::cli
