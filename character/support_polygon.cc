// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "character/support_polygon.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "objectives/convex_hull.h"

namespace ikopt {
namespace {

// Signed area of a closed 2D polygon (counter-clockwise > 0).
double PolygonArea(const std::vector<Eigen::Vector2d>& p) {
  double a = 0.0;
  for (size_t i = 0; i < p.size(); ++i) {
    const Eigen::Vector2d& u = p[i];
    const Eigen::Vector2d& v = p[(i + 1) % p.size()];
    a += u.x() * v.y() - v.x() * u.y();
  }
  return 0.5 * a;
}

Eigen::Vector3d VertexMean(const std::vector<Eigen::Vector3d>& polygon) {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& v : polygon) centre += v;
  centre /= static_cast<double>(polygon.size());
  return centre;
}

}  // namespace

std::vector<Eigen::Vector3d> FootprintSupportPolygon(const std::vector<Footprint>& feet,
                                                     const Eigen::Vector3d& up_W) {
  const Eigen::Vector3d e1 = up_W.unitOrthogonal();
  const Eigen::Vector3d e2 = up_W.cross(e1);
  std::vector<Eigen::Vector2d> pts;
  double height = 0.0;
  int count = 0;
  for (const Footprint& foot : feet) {
    const std::vector<Eigen::Vector3d>& p = foot.p_W;
    if (p.empty()) continue;
    for (const Eigen::Vector3d& x : p) {
      height += up_W.dot(x);
      ++count;
    }
    const Eigen::Vector2d a(e1.dot(p.front()), e2.dot(p.front()));
    const Eigen::Vector2d b(e1.dot(p.back()), e2.dot(p.back()));
    Eigen::Vector2d u = b - a;
    const double hw = foot.half_width;
    if (u.norm() < 1e-6) {
      for (int sx : {-1, 1}) {
        for (int sy : {-1, 1}) pts.push_back(a + Eigen::Vector2d(sx * hw, sy * hw));
      }
      continue;
    }
    u.normalize();
    const Eigen::Vector2d side(-u.y(), u.x());
    for (const Eigen::Vector3d& x : p) {
      const Eigen::Vector2d q(e1.dot(x), e2.dot(x));
      pts.push_back(q + hw * side);
      pts.push_back(q - hw * side);
    }
  }
  std::vector<Eigen::Vector3d> out;
  if (count == 0) return out;
  std::vector<Eigen::Vector2d> hull = ConvexHull(pts);
  if (hull.size() < 3 || std::abs(PolygonArea(hull)) < 1e-6) return out;
  height /= count;
  for (const Eigen::Vector2d& h : hull) out.push_back(h.x() * e1 + h.y() * e2 + height * up_W);
  return out;
}

double ScaleToContain(const std::vector<Eigen::Vector3d>& polygon, const Eigen::Vector3d& p_W,
                      const Eigen::Vector3d& up_W) {
  const Eigen::Vector3d centre = VertexMean(polygon);
  double lambda = 1.0;
  for (size_t k = 0; k < polygon.size(); ++k) {
    const Eigen::Vector3d e = polygon[(k + 1) % polygon.size()] - polygon[k];
    Eigen::Vector3d n = e.cross(up_W);
    n -= n.dot(up_W) * up_W;
    if (n.norm() < 1e-12) continue;
    n.normalize();
    const double edge = n.dot(polygon[k] - centre);  // > 0: distance of the edge from the centre
    if (edge <= 1e-12) continue;
    lambda = std::max(lambda, 1.05 * n.dot(p_W - centre) / edge);
  }
  return lambda;
}

std::vector<Eigen::Vector3d> ScalePolygon(std::vector<Eigen::Vector3d> polygon, double lambda) {
  if (polygon.empty()) return polygon;
  const Eigen::Vector3d centre = VertexMean(polygon);
  for (Eigen::Vector3d& v : polygon) v = centre + lambda * (v - centre);
  return polygon;
}

}  // namespace ikopt
