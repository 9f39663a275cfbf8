// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// FclCollisionCheck: the independent judge of the collision protocol (bench/collision_protocol.h)
// — "is this configuration in collision?" answered by FCL 0.7 (fcl::collide) on the ORIGINAL
// geometry, not on ikopt's convex hulls: a mesh shape of the CollisionModel (PlacedShape::source,
// the resolved mesh file; read with assimp, triangulated, unit scale) becomes an FCL triangle
// mesh (BVHModel<OBBRSS>); spheres, boxes, cylinders and capsules their FCL primitives with the
// same sizes; an obstacle's half space an fcl::Halfspace; a mesh obstacle (only its hull is
// kept by the goal-file reader) the triangles of that hull.
//
// Pairs judged: the self pairs the AllowedCollisionMatrix leaves checked (so adjacent and rigid
// links touching are not collisions, as for the goal) and every (link, obstacle) pair except an
// obstacle and the link it is attached to. Triangle meshes are surfaces to FCL: a shape wholly
// inside a mesh without touching its triangles is not reported (the usual FCL/MoveIt limit).
//
// Frames: link shapes at X_WS = X_WL(θ) X_LS (Kinematics::FramePose); obstacles at X_PS in the
// world or in their link's frame. Units: metres.
//
// Thread-safety: immutable after construction; InCollision builds its FCL objects on the stack,
// so one check may be used by several threads at once.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "collision/allowed_pairs.h"
#include "collision/collision_model.h"
#include "common/expected.h"
#include "objectives/collision_goal.h"
#include "skeleton/kinematics.h"

namespace fcl {
template <typename S>
class CollisionGeometry;
}  // namespace fcl

namespace ikopt::bench {

/// The triangles of every mesh in a mesh file (assimp: triangulated, node transforms applied,
/// unit scale, metres as stored) as an FCL triangle mesh (BVHModel<OBBRSS>). Returns an error
/// naming the file if assimp cannot read it or it has no triangles. Each call uses its own
/// importer (calls may run concurrently).
Expected<std::shared_ptr<fcl::CollisionGeometry<double>>> FclMeshFromFile(const std::string& path);

class FclCollisionCheck {
 public:
  /// Reads the original meshes. Returns an error naming the mesh file that assimp cannot read.
  static Expected<FclCollisionCheck> Make(std::shared_ptr<const CollisionModel> model,
                                          const AllowedCollisionMatrix& allowed,
                                          const std::vector<CollisionObstacle>& obstacles);

  /// True if some judged pair collides at kin (updated to the configuration) or, with
  /// clearance > 0 (m), is closer than that by fcl::distance on the same geometry (a pair with
  /// a half space: collision only). If `pair` is given, it receives "a / b" of the first such
  /// pair found.
  bool InCollision(const Kinematics& kin, std::string* pair = nullptr,
                   double clearance = 0.0) const;

  int num_self_pairs() const { return static_cast<int>(self_pairs_.size()); }
  int num_obstacle_pairs() const { return static_cast<int>(obstacle_pairs_.size()); }

  struct Geometry;  // one FCL geometry with its placement (defined in the .cc)

 private:
  FclCollisionCheck() = default;
  std::shared_ptr<const CollisionModel> model_;
  std::vector<std::vector<std::shared_ptr<const Geometry>>> link_geometry_;  // per link entry
  std::vector<std::shared_ptr<const Geometry>> obstacle_geometry_;
  std::vector<std::string> obstacle_names_;
  std::vector<std::optional<FrameId>> obstacle_link_;  // attached to this link, or world-fixed
  std::vector<std::pair<int, int>> self_pairs_;      // link entries
  std::vector<std::pair<int, int>> obstacle_pairs_;  // (link entry, obstacle)
};

}  // namespace ikopt::bench
