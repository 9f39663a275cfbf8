// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "collision/mesh_hull.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <set>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

namespace ikopt {
namespace {

void CollectVertices(const aiScene* scene, const aiNode* node, const aiMatrix4x4& parent,
                     const Eigen::Vector3d& scale, std::vector<Eigen::Vector3d>* out) {
  const aiMatrix4x4 X = parent * node->mTransformation;
  for (unsigned m = 0; m < node->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[node->mMeshes[m]];
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D p = X * mesh->mVertices[v];
      out->push_back(Eigen::Vector3d(p.x, p.y, p.z).cwiseProduct(scale));
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) {
    CollectVertices(scene, node->mChildren[c], X, scale, out);
  }
}

}  // namespace

Expected<Shape> ConvexHullOfPoints(const std::vector<Eigen::Vector3d>& points,
                                   const std::string& source) {
  using Result = Expected<Shape>;
  if (points.size() < 4) return Result::Error(source + ": fewer than 4 vertices, zero volume");
  std::vector<coordT> coords;
  coords.reserve(points.size() * 3);
  for (const auto& p : points) {
    if (!p.allFinite()) return Result::Error(source + ": vertex not finite");
    coords.insert(coords.end(), {p.x(), p.y(), p.z()});
  }
  // qhull writes its diagnostics to a FILE*: collect them in memory, not on stderr.
  char* err_text = nullptr;
  size_t err_size = 0;
  FILE* err = open_memstream(&err_text, &err_size);
  qhT qh_storage;
  qhT* qh = &qh_storage;
  qh_zero(qh, err);
  char options[] = "qhull Qt";
  const int code = qh_new_qhull(qh, 3, static_cast<int>(points.size()), coords.data(), False,
                                options, nullptr, err);
  auto data = std::make_shared<ConvexHullData>();
  if (code == 0) {
    // Hull vertices renumbered 0..n-1.
    std::vector<int> index(points.size(), -1);
    vertexT* vertex;
    FORALLvertices {
      const int id = qh_pointid(qh, vertex->point);
      index[id] = static_cast<int>(data->vertices.size());
      data->vertices.push_back(points[id]);
    }
    std::vector<std::set<int>> nb(data->vertices.size());
    facetT* facet;
    FORALLfacets {
      if (facet->upperdelaunay) continue;
      std::array<int, 3> f{};
      int k = 0;
      vertexT** vertexp;
      FOREACHvertex_(facet->vertices) {
        if (k < 3) f[k] = index[qh_pointid(qh, vertex->point)];
        ++k;
      }
      if (k != 3) continue;  // "Qt" triangulates every facet
      const Eigen::Vector3d n(facet->normal[0], facet->normal[1], facet->normal[2]);
      const auto& V = data->vertices;
      if ((V[f[1]] - V[f[0]]).cross(V[f[2]] - V[f[0]]).dot(n) < 0.0) std::swap(f[1], f[2]);
      data->faces.push_back(f);
      for (int a = 0; a < 3; ++a) {
        nb[f[a]].insert(f[(a + 1) % 3]);
        nb[f[a]].insert(f[(a + 2) % 3]);
      }
    }
    for (const auto& s : nb) data->neighbours.emplace_back(s.begin(), s.end());
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  std::fclose(err);
  std::free(err_text);
  if (code != 0 || data->faces.size() < 4) {
    return Result::Error(source + ": mesh has zero volume (flat or degenerate vertices)");
  }
  // Volume by the divergence theorem, about the vertex centroid.
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& v : data->vertices) c += v;
  c /= static_cast<double>(data->vertices.size());
  double volume = 0.0;
  for (const auto& f : data->faces) {
    const auto& V = data->vertices;
    volume += (V[f[0]] - c).dot((V[f[1]] - c).cross(V[f[2]] - c)) / 6.0;
  }
  data->volume = volume;
  double extent = 0.0;
  for (const auto& v : data->vertices) extent = std::max(extent, (v - c).norm());
  if (!(volume > 1e-12 * extent * extent * extent)) {
    return Result::Error(source + ": mesh has zero volume (flat or degenerate vertices)");
  }
  return Shape::Convex(std::move(data));
}

Expected<Shape> LoadMeshHull(const std::string& path, const Eigen::Vector3d& scale) {
  using Result = Expected<Shape>;
  if (!scale.allFinite() || (scale.array() == 0.0).any()) {
    return Result::Error(path + ": mesh scale must be finite and non-zero");
  }
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path, aiProcess_JoinIdenticalVertices);
  if (!scene || !scene->mRootNode) {
    std::string why = importer.GetErrorString();
    for (char& c : why) {
      if (c == '\n' || c == '\r') c = ' ';
    }
    return Result::Error(path + ": cannot read mesh (" + why + ")");
  }
  std::vector<Eigen::Vector3d> points;
  CollectVertices(scene, scene->mRootNode, aiMatrix4x4(), scale, &points);
  if (points.empty()) return Result::Error(path + ": mesh has no vertices");
  return ConvexHullOfPoints(points, path);
}

}  // namespace ikopt
