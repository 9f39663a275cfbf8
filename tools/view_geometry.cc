// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "tools/view_geometry.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <assimp/Importer.hpp>
#include <cstdint>

#include "io/collision_loader.h"
#include "io/urdfdom_common.h"
#include "tools/view_scene.h"

namespace ikopt::cli {
namespace {

using nlohmann::json;

json Pose7(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.rotation());
  const Eigen::Vector3d p = X.translation();
  return json::array({p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w()});
}

// Triangles of a mesh file, vertices scaled component-wise; empty json on failure.
json MeshShape(const std::string& path, const Eigen::Vector3d& scale, int* triangles) {
  Assimp::Importer importer;
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                  aiProcess_PreTransformVertices);
  if (!scene || scene->mNumMeshes == 0) return json();
  std::vector<float> vertices;
  std::vector<std::uint32_t> indices;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    const auto base = static_cast<std::uint32_t>(vertices.size() / 3);
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D& p = mesh->mVertices[v];
      vertices.push_back(static_cast<float>(p.x * scale.x()));
      vertices.push_back(static_cast<float>(p.y * scale.y()));
      vertices.push_back(static_cast<float>(p.z * scale.z()));
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines after triangulation
      for (int k = 0; k < 3; ++k) indices.push_back(base + face.mIndices[k]);
    }
  }
  if (indices.empty()) return json();
  *triangles += static_cast<int>(indices.size() / 3);
  return {{"type", "mesh"},
          {"vertices", Base64(vertices.data(), vertices.size() * sizeof(float))},
          {"indices", Base64(indices.data(), indices.size() * sizeof(std::uint32_t))}};
}

// The SHAPE of one URDF geometry at `origin`; empty json if it cannot be drawn (a mesh that is
// missing: its file name goes to *missing).
json GeometryShape(const urdf::GeometrySharedPtr& g, const urdf::Pose& origin,
                   const std::string& base_dir, const std::vector<std::string>& packages,
                   LinkGeometryJson* out, std::vector<std::string>* missing) {
  if (!g) return json();
  json shape;
  switch (g->type) {
    case urdf::Geometry::SPHERE:
      shape = {{"type", "sphere"}, {"radius", static_cast<const urdf::Sphere&>(*g).radius}};
      break;
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(*g);
      shape = {{"type", "box"}, {"size", json::array({b.dim.x, b.dim.y, b.dim.z})}};
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(*g);
      shape = {{"type", "cylinder"}, {"radius", c.radius}, {"length", c.length}};
      break;
    }
    case urdf::Geometry::MESH: {
      const auto& m = static_cast<const urdf::Mesh&>(*g);
      Expected<std::string> path = ResolveMeshPath(m.filename, base_dir, packages);
      if (path.ok()) {
        shape = MeshShape(path.value(), Eigen::Vector3d(m.scale.x, m.scale.y, m.scale.z),
                          &out->triangles);
        if (!shape.is_null()) out->meshes_loaded += 1;
      }
      if (shape.is_null()) missing->push_back(m.filename);
      break;
    }
    default:
      break;
  }
  if (!shape.is_null()) shape["pose"] = Pose7(UrdfPoseToIsometry(origin));
  return shape;
}

}  // namespace

Expected<LinkGeometryJson> UrdfLinkGeometry(const std::string& xml, const std::string& source,
                                            const std::string& base_dir,
                                            const std::vector<std::string>& package_paths) {
  urdf::ModelInterfaceSharedPtr model;
  {
    std::lock_guard<std::mutex> lock(UrdfParseMutex());
    UrdfMessageCollector handler;
    console_bridge::useOutputHandler(&handler);
    try {
      model = urdf::parseURDF(xml);
    } catch (const std::exception&) {
      model.reset();
    }
    console_bridge::restorePreviousOutputHandler();
  }
  if (!model) return Expected<LinkGeometryJson>::Error(source + ": not a valid URDF");
  const std::vector<std::string> packages = PackagePathsWithEnvironment(package_paths);
  LinkGeometryJson out;
  for (const auto& [name, link] : model->links_) {
    json shapes = json::array();
    std::vector<std::string> missing_visual, missing_collision;
    for (const auto& v : link->visual_array) {
      if (!v) continue;
      json s = GeometryShape(v->geometry, v->origin, base_dir, packages, &out, &missing_visual);
      if (!s.is_null()) shapes.push_back(std::move(s));
    }
    // No visual drawn, or a visual mesh missing: the collision elements instead.
    if (shapes.empty() || !missing_visual.empty()) {
      json collision = json::array();
      for (const auto& c : link->collision_array) {
        if (!c) continue;
        json s =
            GeometryShape(c->geometry, c->origin, base_dir, packages, &out, &missing_collision);
        if (!s.is_null()) collision.push_back(std::move(s));
      }
      if (!collision.empty()) {
        shapes = std::move(collision);
        missing_visual.clear();
      }
    }
    for (auto* m : {&missing_visual, &missing_collision}) {
      out.missing.insert(out.missing.end(), m->begin(), m->end());
    }
    if (!shapes.empty()) out.shapes[name] = std::move(shapes);
  }
  return out;
}

}  // namespace ikopt::cli
