// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "collision/collision_model.h"

#include <stdexcept>

namespace ikopt {

void BoundingSphere(const Shape& s, const Eigen::Isometry3d& X_LS, Eigen::Vector3d* p_LC,
                    double* radius) {
  if (s.type() == ShapeType::kConvex) {
    // Centre of the vertices' axis-aligned box: tighter than the hull frame's origin.
    Eigen::Vector3d lo = s.hull()->vertices[0], hi = lo;
    for (const auto& v : s.hull()->vertices) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    const Eigen::Vector3d c = 0.5 * (lo + hi);
    double r = 0.0;
    for (const auto& v : s.hull()->vertices) r = std::max(r, (v - c).norm());
    *p_LC = X_LS * c;
    *radius = r;
    return;
  }
  *p_LC = X_LS.translation();
  *radius = s.BoundingRadius();
}

void CollisionModel::AddShape(const std::string& link, FrameId frame, PlacedShape shape) {
  if (!shape.shape.is_bounded()) {
    throw std::invalid_argument("collision model: link '" + link + "': half spaces are world-only");
  }
  if (!shape.X_LS.matrix().allFinite()) {
    throw std::invalid_argument("collision model: link '" + link + "': origin not finite");
  }
  auto index = Find(link);
  if (!index) {
    LinkGeometry g;
    g.link = link;
    g.frame = frame;
    links_.push_back(g);
    index = num_links() - 1;
  }
  LinkGeometry& g = links_[*index];
  BoundingSphere(shape.shape, shape.X_LS, &shape.p_LC, &shape.bounding_radius);
  g.shapes.push_back(std::move(shape));
  // Bounding sphere of the per-shape spheres: centre at the mean of their centres.
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  std::vector<std::pair<Eigen::Vector3d, double>> spheres;
  for (const auto& ps : g.shapes) {
    spheres.emplace_back(ps.p_LC, ps.bounding_radius);
    c += ps.p_LC;
  }
  c /= static_cast<double>(spheres.size());
  double r = 0.0;
  for (const auto& [ci, ri] : spheres) r = std::max(r, (ci - c).norm() + ri);
  g.p_LC = c;
  g.bounding_radius = r;
}

std::optional<int> CollisionModel::Find(const std::string& link) const {
  for (int i = 0; i < num_links(); ++i) {
    if (links_[i].link == link) return i;
  }
  return std::nullopt;
}

}  // namespace ikopt
