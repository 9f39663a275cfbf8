// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// CollisionModel: the collision geometry of a skeleton, kept apart from the Skeleton itself so a
// model without collision elements is unchanged. Each entry is one link (a link frame of the
// skeleton) with its shapes, each placed in the link frame L by X_LS (URDF <collision><origin>),
// and a bounding sphere (centre p_LC in L, radius in m) enclosing all of them — the broad phase.
//
// World poses: X_WS = X_WL(θ) X_LS, with X_WL from Kinematics::FramePose.
//
// Thread-safety: immutable once built; share it as std::shared_ptr<const CollisionModel>.
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "collision/shape.h"
#include "skeleton/ids.h"

namespace ikopt {

struct PlacedShape {
  Shape shape;
  Eigen::Isometry3d X_LS = Eigen::Isometry3d::Identity();  ///< pose in the link frame
  std::string source;  ///< where it came from (e.g. the mesh file), for reports
  /// A sphere enclosing this shape (centre in L, m; BoundingSphere), set by
  /// CollisionModel::AddShape: the per-shape broad phase inside a link pair.
  Eigen::Vector3d p_LC = Eigen::Vector3d::Zero();
  double bounding_radius = 0.0;  ///< m
};

struct LinkGeometry {
  std::string link;   ///< link name
  FrameId frame;      ///< the link's frame in the skeleton
  std::vector<PlacedShape> shapes;
  Eigen::Vector3d p_LC = Eigen::Vector3d::Zero();  ///< bounding sphere centre in L, m
  double bounding_radius = 0.0;                     ///< m
};

class CollisionModel {
 public:
  /// Adds a shape to a link (creating its entry); recomputes that link's bounding sphere.
  /// Throws std::invalid_argument for a half space (links carry bounded shapes only) or a
  /// non-finite pose.
  void AddShape(const std::string& link, FrameId frame, PlacedShape shape);

  int num_links() const { return static_cast<int>(links_.size()); }
  const LinkGeometry& link(int i) const { return links_.at(i); }
  const std::vector<LinkGeometry>& links() const { return links_; }
  /// Index of the entry for `link`, or nullopt if that link has no geometry.
  std::optional<int> Find(const std::string& link) const;

 private:
  std::vector<LinkGeometry> links_;
};

/// A sphere about p_SC enclosing shape `s` placed by X_LS: returns the centre (in L) and
/// radius. Used for bounding spheres of links and obstacles.
void BoundingSphere(const Shape& s, const Eigen::Isometry3d& X_LS, Eigen::Vector3d* p_LC,
                    double* radius);

}  // namespace ikopt
