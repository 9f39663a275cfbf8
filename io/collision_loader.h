// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Collision geometry of a URDF: every link's <collision> elements (sphere, box, cylinder, mesh
// with scale; each with its <origin> in the link frame) become a CollisionModel bound to the
// frames of an already-loaded Skeleton (io/urdf_loader.h), plus the allowed-collision matrix
// (collision/allowed_pairs.h) from the topology, random sampling, an optional SRDF's
// <disable_collisions> and explicit ignore pairs. The Skeleton is not touched: a model without
// <collision> elements loads exactly as before, and its CollisionModel is empty.
//
// Meshes become their convex hulls (collision/mesh_hull.h). Mesh file names resolve as:
//   package://NAME/REST  for each package directory DIR in order (options.package_paths, then
//                        the colon-separated IKOPT_PACKAGE_PATH environment variable):
//                        DIR/NAME/REST, then DIR/REST; then the URDF's own folder joined with
//                        the longest suffix of REST that exists there;
//   file:///ABS          ABS;
//   anything else        relative to the URDF's folder (absolute paths as they are).
// A mesh that resolves nowhere is an error naming the file, the link and every path tried
// (with ignore_missing_meshes: a warning, and that link gets no geometry from it).
// <capsule radius length> (length of the core segment, as in SDF and Drake) is read too: urdfdom
// drops geometry it does not know, so the loader reads capsules from the XML itself. Any other
// unknown <geometry> child is a warning ("unsupported collision geometry, ignored").
//
// Thread-safety: may run on several threads at once (urdfdom parses hold io's parse mutex).
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "collision/allowed_pairs.h"
#include "collision/collision_model.h"
#include "common/expected.h"
#include "skeleton/skeleton.h"

namespace ikopt {

struct CollisionLoadOptions {
  std::vector<std::string> package_paths;  ///< searched before IKOPT_PACKAGE_PATH
  bool ignore_missing_meshes = false;
  AllowedPairOptions pairs;                ///< topology and sampling rules
  std::string srdf_path;                   ///< optional SRDF with <disable_collisions>
  std::vector<std::pair<std::string, std::string>> ignore_pairs;  ///< link names
};

struct CollisionSetup {
  std::shared_ptr<const CollisionModel> model;
  AllowedCollisionMatrix allowed;
  std::vector<std::string> warnings;  ///< one line each (missing meshes when ignored)
};

/// Reads the collision elements of URDF file `path` for `skeleton` (loaded from the same file).
Expected<CollisionSetup> LoadUrdfCollision(const std::string& path, const Skeleton& skeleton,
                                           const CollisionLoadOptions& options = {});
/// Same from URDF text; relative mesh paths resolve against `base_dir`.
Expected<CollisionSetup> LoadUrdfCollisionString(const std::string& xml,
                                                 const std::string& source_name,
                                                 const std::string& base_dir,
                                                 const Skeleton& skeleton,
                                                 const CollisionLoadOptions& options = {});

/// Resolves a URDF mesh file name as described above. Returns the path, or an error listing the
/// paths tried.
Expected<std::string> ResolveMeshPath(const std::string& uri, const std::string& base_dir,
                                      const std::vector<std::string>& package_paths);

/// The package directories of `explicit_paths` followed by those of IKOPT_PACKAGE_PATH.
std::vector<std::string> PackagePathsWithEnvironment(const std::vector<std::string>& explicit_paths);

}  // namespace ikopt
