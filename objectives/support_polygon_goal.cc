// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "objectives/support_polygon_goal.h"

#include <cmath>
#include <stdexcept>

#include "objectives/check.h"

namespace ikopt {

SupportPolygonGoal::SupportPolygonGoal(const Skeleton& skeleton,
                                       const std::vector<Eigen::Vector3d>& polygon_W,
                                       std::optional<FrameId> root, const Eigen::Vector3d& up_W,
                                       std::optional<double> height)
    : root_(root ? *root : skeleton.root_frame()), height_(height) {
  const std::string field = "support_polygon.polygon";
  up_ = check::UnitVector(up_W, "support_polygon.up");
  if (root) {
    CheckFrame(skeleton, *root, "support_polygon.root");
    if (!skeleton.frame(*root).is_link) {
      throw std::invalid_argument("support_polygon.root: '" + skeleton.frame(*root).name +
                                  "' is not a link");
    }
  }
  const double mass = root ? skeleton.SubtreeMass(*root) : skeleton.TotalMass();
  if (!(mass > 0.0)) {
    throw std::invalid_argument("support_polygon.root: the subtree of '" +
                                skeleton.frame(root_).name + "' has no mass");
  }
  if (height) check::Finite(*height, "support_polygon.height");
  const int K = static_cast<int>(polygon_W.size());
  if (K < 3) {
    throw std::invalid_argument(field + ": needs at least 3 points, got " + std::to_string(K));
  }
  for (int k = 0; k < K; ++k) check::Finite(polygon_W[k], field + "[" + std::to_string(k) + "]");

  // Ground plane and an in-plane basis (e1, e2) with e1 × e2 = û.
  h0_ = 0.0;
  for (const auto& v : polygon_W) h0_ += up_.dot(v);
  h0_ /= K;
  const Eigen::Vector3d helper =
      std::abs(up_.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d e1 = (helper - helper.dot(up_) * up_).normalized();
  const Eigen::Vector3d e2 = up_.cross(e1);
  std::vector<Eigen::Vector2d> p(K);
  double scale = 0.0;
  for (int k = 0; k < K; ++k) {
    p[k] = Eigen::Vector2d(e1.dot(polygon_W[k]), e2.dot(polygon_W[k]));
    scale = std::max(scale, p[k].cwiseAbs().maxCoeff());
  }
  const double eps = 1e-12 * std::max(1.0, scale);
  for (int k = 0; k < K; ++k) {
    if ((p[(k + 1) % K] - p[k]).norm() <= eps) {
      throw std::invalid_argument(field + ": points " + std::to_string(k) + " and " +
                                  std::to_string((k + 1) % K) + " coincide");
    }
  }
  // Convexity: every turn has the same sign and the turns add up to one full revolution
  // (a pentagram turns the same way at every corner but winds twice).
  double area2 = 0.0, turning = 0.0;
  int positive = 0, negative = 0;
  for (int k = 0; k < K; ++k) {
    const Eigen::Vector2d a = p[(k + 1) % K] - p[k];
    const Eigen::Vector2d b = p[(k + 2) % K] - p[(k + 1) % K];
    const double cross = a.x() * b.y() - a.y() * b.x();
    const double tol = 1e-12 * a.norm() * b.norm();
    if (cross > tol) ++positive;
    if (cross < -tol) ++negative;
    turning += std::atan2(cross, a.dot(b));
    area2 += p[k].x() * p[(k + 1) % K].y() - p[(k + 1) % K].x() * p[k].y();
  }
  if (std::abs(area2) <= eps * eps) throw std::invalid_argument(field + ": zero area");
  if ((positive > 0 && negative > 0) || std::abs(std::abs(turning) - 2.0 * M_PI) > 1e-6) {
    throw std::invalid_argument(field + ": not convex (or self-intersecting)");
  }
  const bool ccw = area2 > 0.0;
  for (int i = 0; i < K; ++i) {
    const int k = ccw ? i : K - 1 - i;
    const int k1 = ccw ? (k + 1) % K : (k + K - 1) % K;
    const Eigen::Vector2d a = p[k], b = p[k1];
    const Eigen::Vector2d t = (b - a).normalized();
    const Eigen::Vector2d n(t.y(), -t.x());  // right of the edge = outside for ccw order
    vertices_.push_back(a.x() * e1 + a.y() * e2 + h0_ * up_);
    normals_.push_back(n.x() * e1 + n.y() * e2);
  }
}

Eigen::Vector3d SupportPolygonGoal::CenterOfMass(const Kinematics& kin) const {
  return kin.CenterOfMass(root_);
}

double SupportPolygonGoal::SignedDistance(const Kinematics& kin) const {
  const Eigen::Vector3d c = CenterOfMass(kin);
  double s = -INFINITY;
  for (size_t k = 0; k < normals_.size(); ++k) s = std::max(s, normals_[k].dot(c - vertices_[k]));
  return s;
}

void SupportPolygonGoal::Evaluate(const Kinematics& kin, Eigen::Ref<Eigen::VectorXd> r,
                                  Eigen::Ref<Eigen::MatrixXd>* J) const {
  const Eigen::Vector3d c = CenterOfMass(kin);
  const int K = static_cast<int>(normals_.size());
  bool any_active = height_.has_value();
  for (int k = 0; k < K; ++k) {
    const double s = normals_[k].dot(c - vertices_[k]);
    r[k] = s > 0.0 ? s : 0.0;
    any_active |= s > 0.0;
  }
  if (height_) r[K] = up_.dot(c) - (h0_ + *height_);
  if (!J || !any_active) return;
  Eigen::MatrixXd J_c;
  kin.CenterOfMassJacobian(root_, &J_c);
  for (int k = 0; k < K; ++k) {
    if (r[k] > 0.0) J->row(k).noalias() += normals_[k].transpose() * J_c;
  }
  if (height_) J->row(K).noalias() += up_.transpose() * J_c;
}

GoalError SupportPolygonGoal::ErrorOf(const Eigen::Ref<const Eigen::VectorXd>& r) const {
  GoalError e;
  e.position = r.norm();
  return e;
}

}  // namespace ikopt
