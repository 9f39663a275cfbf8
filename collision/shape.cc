// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "collision/shape.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace ikopt {
namespace {

void CheckPositive(double x, const char* field) {
  if (!std::isfinite(x) || !(x > 0.0)) {
    throw std::invalid_argument(std::string(field) + ": must be finite and > 0");
  }
}

// Directions of the start table of a hull: the 6 axes and the 8 cube diagonals (unnormalised:
// only the comparison of dot products per direction matters).
constexpr double kStartDirections[14][3] = {
    {1, 0, 0},  {-1, 0, 0}, {0, 1, 0},   {0, -1, 0}, {0, 0, 1},   {0, 0, -1},  {1, 1, 1},
    {1, 1, -1}, {1, -1, 1}, {1, -1, -1}, {-1, 1, 1}, {-1, 1, -1}, {-1, -1, 1}, {-1, -1, -1}};

}  // namespace

const char* ShapeTypeName(ShapeType type) {
  switch (type) {
    case ShapeType::kSphere: return "sphere";
    case ShapeType::kBox: return "box";
    case ShapeType::kCylinder: return "cylinder";
    case ShapeType::kCapsule: return "capsule";
    case ShapeType::kConvex: return "convex";
    case ShapeType::kHalfSpace: return "half_space";
  }
  return "unknown";
}

Shape Shape::Sphere(double radius) {
  CheckPositive(radius, "sphere.radius");
  Shape s;
  s.type_ = ShapeType::kSphere;
  s.radius_ = radius;
  return s;
}

Shape Shape::Box(const Eigen::Vector3d& size) {
  CheckPositive(size.x(), "box.size[0]");
  CheckPositive(size.y(), "box.size[1]");
  CheckPositive(size.z(), "box.size[2]");
  Shape s;
  s.type_ = ShapeType::kBox;
  s.half_ = 0.5 * size;
  return s;
}

Shape Shape::Cylinder(double radius, double length) {
  CheckPositive(radius, "cylinder.radius");
  CheckPositive(length, "cylinder.length");
  Shape s;
  s.type_ = ShapeType::kCylinder;
  s.radius_ = radius;
  s.half_length_ = 0.5 * length;
  return s;
}

Shape Shape::Capsule(double radius, double length) {
  CheckPositive(radius, "capsule.radius");
  if (!std::isfinite(length) || length < 0.0) {
    throw std::invalid_argument("capsule.length: must be finite and >= 0");
  }
  Shape s;
  s.type_ = ShapeType::kCapsule;
  s.radius_ = radius;
  s.half_length_ = 0.5 * length;
  return s;
}

Shape Shape::Convex(std::shared_ptr<const ConvexHullData> hull) {
  if (!hull || hull->vertices.size() < 4) {
    throw std::invalid_argument("convex: needs at least 4 vertices");
  }
  for (const auto& v : hull->vertices) {
    if (!v.allFinite()) throw std::invalid_argument("convex: vertex not finite");
  }
  if (!(hull->volume > 0.0)) throw std::invalid_argument("convex: zero volume");
  if (hull->neighbours.size() != hull->vertices.size()) {
    throw std::invalid_argument("convex: neighbour lists do not match the vertices");
  }
  Shape s;
  s.type_ = ShapeType::kConvex;
  const auto& V = hull->vertices;
  for (int k = 0; k < kNumStarts; ++k) {
    const Eigen::Vector3d u(kStartDirections[k][0], kStartDirections[k][1], kStartDirections[k][2]);
    int best = 0;
    for (int i = 1; i < static_cast<int>(V.size()); ++i) {
      if (u.dot(V[i]) > u.dot(V[best])) best = i;
    }
    s.start_vertex_[k] = best;
  }
  s.hull_ = std::move(hull);
  return s;
}

Shape Shape::HalfSpace() {
  Shape s;
  s.type_ = ShapeType::kHalfSpace;
  return s;
}

double Shape::inflation() const {
  return (type_ == ShapeType::kSphere || type_ == ShapeType::kCapsule) ? radius_ : 0.0;
}

Eigen::Vector3d Shape::CoreSupport(const Eigen::Vector3d& d) const {
  int start = -1;
  return CoreSupport(d, &start);
}

Eigen::Vector3d Shape::CoreSupport(const Eigen::Vector3d& d, int* vertex_hint) const {
  switch (type_) {
    case ShapeType::kSphere: return Eigen::Vector3d::Zero();
    case ShapeType::kCapsule: return Eigen::Vector3d(0, 0, d.z() >= 0.0 ? half_length_ : -half_length_);
    case ShapeType::kBox:
      return Eigen::Vector3d(d.x() >= 0.0 ? half_.x() : -half_.x(),
                             d.y() >= 0.0 ? half_.y() : -half_.y(),
                             d.z() >= 0.0 ? half_.z() : -half_.z());
    case ShapeType::kCylinder: {
      const double rho = std::hypot(d.x(), d.y());
      Eigen::Vector3d p(0, 0, d.z() >= 0.0 ? half_length_ : -half_length_);
      if (rho > 0.0) {
        p.x() = radius_ * d.x() / rho;
        p.y() = radius_ * d.y() / rho;
      }
      return p;
    }
    case ShapeType::kConvex: {
      // Hill climbing over the edge graph: on a convex polytope a vertex with no better
      // neighbour is a global maximiser of dᵀx.
      const auto& V = hull_->vertices;
      const auto& N = hull_->neighbours;
      const int n_v = static_cast<int>(V.size());
      int best;
      double best_dot;
      if (*vertex_hint >= 0 && *vertex_hint < n_v) {
        best = *vertex_hint;
        best_dot = d.dot(V[best]);
      } else {  // cold start: the best vertex of the start table
        best = start_vertex_[0];
        best_dot = d.dot(V[best]);
        for (int k = 1; k < kNumStarts; ++k) {
          const double dot = d.dot(V[start_vertex_[k]]);
          if (dot > best_dot) {
            best_dot = dot;
            best = start_vertex_[k];
          }
        }
      }
      for (bool improved = true; improved;) {
        improved = false;
        for (int n : N[best]) {
          const double dot = d.dot(V[n]);
          if (dot > best_dot) {
            best_dot = dot;
            best = n;
            improved = true;
          }
        }
      }
      *vertex_hint = best;
      return V[best];
    }
    case ShapeType::kHalfSpace: break;
  }
  return Eigen::Vector3d::Zero();
}

Eigen::Vector3d Shape::Support(const Eigen::Vector3d& d) const {
  Eigen::Vector3d p = CoreSupport(d);
  const double r = inflation();
  const double n = d.norm();
  if (r > 0.0 && n > 0.0) p += (r / n) * d;
  return p;
}

double Shape::BoundingRadius() const {
  switch (type_) {
    case ShapeType::kSphere: return radius_;
    case ShapeType::kCapsule: return half_length_ + radius_;
    case ShapeType::kBox: return half_.norm();
    case ShapeType::kCylinder: return std::hypot(radius_, half_length_);
    case ShapeType::kConvex: {
      double r = 0.0;
      for (const auto& v : hull_->vertices) r = std::max(r, v.norm());
      return r;
    }
    case ShapeType::kHalfSpace: break;
  }
  return std::numeric_limits<double>::infinity();
}

std::string Shape::Describe() const {
  std::ostringstream os;
  os << ShapeTypeName(type_);
  switch (type_) {
    case ShapeType::kSphere: os << " r=" << radius_; break;
    case ShapeType::kCapsule: os << " r=" << radius_ << " length=" << 2 * half_length_; break;
    case ShapeType::kCylinder: os << " r=" << radius_ << " length=" << 2 * half_length_; break;
    case ShapeType::kBox:
      os << " " << 2 * half_.x() << " x " << 2 * half_.y() << " x " << 2 * half_.z();
      break;
    case ShapeType::kConvex:
      os << " " << hull_->vertices.size() << " vertices, " << hull_->faces.size() << " faces";
      break;
    case ShapeType::kHalfSpace: os << " z<=0"; break;
  }
  return os.str();
}

}  // namespace ikopt
