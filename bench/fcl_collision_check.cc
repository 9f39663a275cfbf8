// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "bench/fcl_collision_check.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/halfspace.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

#include <utility>

namespace ikopt::bench {

struct FclCollisionCheck::Geometry {
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  Eigen::Isometry3d X_PS = Eigen::Isometry3d::Identity();  // in the link (or world) frame
  bool half_space = false;  // X_PS is folded into the plane; place at identity
};

namespace {

using GeometryPtr = std::shared_ptr<const FclCollisionCheck::Geometry>;

}  // namespace

Expected<std::shared_ptr<fcl::CollisionGeometryd>> FclMeshFromFile(const std::string& path) {
  using R = Expected<std::shared_ptr<fcl::CollisionGeometryd>>;
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_PreTransformVertices);
  if (!scene) return R::Error(path + ": assimp cannot read the mesh: " + importer.GetErrorString());
  auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  bvh->beginModel();
  int triangles = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      if (mesh->mFaces[f].mNumIndices != 3) continue;
      Eigen::Vector3d p[3];
      for (int k = 0; k < 3; ++k) {
        const aiVector3D v = mesh->mVertices[mesh->mFaces[f].mIndices[k]];
        p[k] = Eigen::Vector3d(v.x, v.y, v.z);
      }
      bvh->addTriangle(p[0], p[1], p[2]);
      ++triangles;
    }
  }
  bvh->endModel();
  if (triangles == 0) return R::Error(path + ": no triangles in the mesh");
  return std::shared_ptr<fcl::CollisionGeometryd>(bvh);
}

namespace {

std::shared_ptr<fcl::CollisionGeometryd> HullMesh(const ConvexHullData& hull) {
  auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  bvh->beginModel();
  for (const auto& f : hull.faces) {
    bvh->addTriangle(hull.vertices[f[0]], hull.vertices[f[1]], hull.vertices[f[2]]);
  }
  bvh->endModel();
  return bvh;
}

// The FCL form of one shape; `source` is the mesh file of a convex shape ("" = use the hull).
Expected<GeometryPtr> Convert(const Shape& s, const Eigen::Isometry3d& X_PS,
                              const std::string& source) {
  auto g = std::make_shared<FclCollisionCheck::Geometry>();
  g->X_PS = X_PS;
  switch (s.type()) {
    case ShapeType::kSphere:
      g->geometry = std::make_shared<fcl::Sphered>(s.radius());
      break;
    case ShapeType::kBox:
      g->geometry = std::make_shared<fcl::Boxd>(2.0 * s.half_extents());
      break;
    case ShapeType::kCylinder:
      g->geometry = std::make_shared<fcl::Cylinderd>(s.radius(), 2.0 * s.half_length());
      break;
    case ShapeType::kCapsule:
      g->geometry = std::make_shared<fcl::Capsuled>(s.radius(), 2.0 * s.half_length());
      break;
    case ShapeType::kConvex: {
      if (source.empty()) {
        g->geometry = HullMesh(*s.hull());
      } else {
        auto mesh = FclMeshFromFile(source);
        if (!mesh.ok()) return Expected<GeometryPtr>::Error(mesh.error());
        g->geometry = mesh.value();
      }
      break;
    }
    case ShapeType::kHalfSpace: {
      const Eigen::Vector3d n = X_PS.linear().col(2);
      g->geometry = std::make_shared<fcl::Halfspaced>(n, n.dot(X_PS.translation()));
      g->half_space = true;
      break;
    }
  }
  return GeometryPtr(g);
}

// True if the two geometries collide or, with clearance > 0, are closer than it (fcl::distance;
// a half space is judged by collision only: FCL has no mesh–half-space distance).
bool Collide(const FclCollisionCheck::Geometry& a, const Eigen::Isometry3d& X_WA,
             const FclCollisionCheck::Geometry& b, const Eigen::Isometry3d& X_WB,
             double clearance) {
  const fcl::CollisionObjectd oa(a.geometry, X_WA);
  const fcl::CollisionObjectd ob(b.geometry, X_WB);
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  if (fcl::collide(&oa, &ob, request, result) > 0) return true;
  if (!(clearance > 0.0) || a.half_space || b.half_space) return false;
  fcl::DistanceRequestd dreq;
  fcl::DistanceResultd dres;
  const double d = fcl::distance(&oa, &ob, dreq, dres);
  return d < clearance;
}

}  // namespace

Expected<FclCollisionCheck> FclCollisionCheck::Make(
    std::shared_ptr<const CollisionModel> model, const AllowedCollisionMatrix& allowed,
    const std::vector<CollisionObstacle>& obstacles) {
  using R = Expected<FclCollisionCheck>;
  FclCollisionCheck c;
  c.model_ = std::move(model);
  for (const LinkGeometry& link : c.model_->links()) {
    std::vector<GeometryPtr> shapes;
    for (const PlacedShape& s : link.shapes) {
      // A convex shape's source is its resolved mesh file (io/collision_loader.cc).
      auto g = Convert(s.shape, s.X_LS, s.shape.type() == ShapeType::kConvex ? s.source : "");
      if (!g.ok()) return R::Error("link '" + link.link + "': " + g.error());
      shapes.push_back(g.value());
    }
    c.link_geometry_.push_back(std::move(shapes));
  }
  c.self_pairs_ = allowed.CheckedPairs();
  for (size_t k = 0; k < obstacles.size(); ++k) {
    const CollisionObstacle& o = obstacles[k];
    auto g = Convert(o.shape, o.X_PS, "");
    if (!g.ok()) return R::Error("obstacle '" + o.name + "': " + g.error());
    c.obstacle_geometry_.push_back(g.value());
    c.obstacle_names_.push_back(o.name);
    for (int l = 0; l < c.model_->num_links(); ++l) {
      if (o.link && *o.link == c.model_->link(l).frame) continue;
      c.obstacle_pairs_.emplace_back(l, static_cast<int>(k));
    }
  }
  // Attached obstacles need their link's pose: remember it through a link-relative placement.
  c.obstacle_link_.resize(obstacles.size());
  for (size_t k = 0; k < obstacles.size(); ++k) c.obstacle_link_[k] = obstacles[k].link;
  return c;
}

bool FclCollisionCheck::InCollision(const Kinematics& kin, std::string* pair,
                                    double clearance) const {
  const int n = model_->num_links();
  std::vector<Eigen::Isometry3d> X_WL(n);
  for (int l = 0; l < n; ++l) X_WL[l] = kin.FramePose(model_->link(l).frame);
  for (const auto& [a, b] : self_pairs_) {
    for (const GeometryPtr& ga : link_geometry_[a]) {
      for (const GeometryPtr& gb : link_geometry_[b]) {
        if (Collide(*ga, X_WL[a] * ga->X_PS, *gb, X_WL[b] * gb->X_PS, clearance)) {
          if (pair) *pair = model_->link(a).link + " / " + model_->link(b).link;
          return true;
        }
      }
    }
  }
  for (const auto& [l, k] : obstacle_pairs_) {
    const Geometry& go = *obstacle_geometry_[k];
    Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
    if (!go.half_space) {
      X_WO = obstacle_link_[k] ? kin.FramePose(*obstacle_link_[k]) * go.X_PS : go.X_PS;
    }
    for (const GeometryPtr& gl : link_geometry_[l]) {
      if (Collide(*gl, X_WL[l] * gl->X_PS, go, X_WO, clearance)) {
        if (pair) *pair = model_->link(l).link + " / " + obstacle_names_[k];
        return true;
      }
    }
  }
  return false;
}

}  // namespace ikopt::bench
