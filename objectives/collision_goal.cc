// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "objectives/collision_goal.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "collision/link_distance.h"
#include "objectives/check.h"
#include "objectives/jacobian_ops.h"

namespace ikopt {

double CollisionGoal::Hinge(double s, double b, double* derivative) {
  if (s <= -b) {
    if (derivative) *derivative = 0.0;
    return 0.0;
  }
  if (s >= b) {
    if (derivative) *derivative = 1.0;
    return s;
  }
  if (derivative) *derivative = (s + b) / (2.0 * b);
  return (s + b) * (s + b) / (4.0 * b);
}

CollisionGoal::CollisionGoal(const Skeleton& skeleton, std::shared_ptr<const CollisionModel> model,
                             const AllowedCollisionMatrix& allowed, CollisionGoalOptions options)
    : model_(std::move(model)), options_(std::move(options)) {
  if (!model_) throw std::invalid_argument("collision.model: null");
  check::NonNegative(options_.margin, "collision.margin");
  check::Positive(options_.smoothing, "collision.smoothing");
  for (const auto& g : model_->links()) {
    if (!g.frame.valid() || g.frame.value >= skeleton.num_frames() ||
        skeleton.frame(g.frame).name != g.link) {
      throw std::invalid_argument("collision.model: link '" + g.link +
                                  "' is not a frame of this skeleton");
    }
  }
  if (options_.self && allowed.num_links() != model_->num_links()) {
    throw std::invalid_argument("collision.allowed: matrix does not match the model");
  }
  const int n = model_->num_links();
  for (size_t k = 0; k < options_.obstacles.size(); ++k) {
    const auto& o = options_.obstacles[k];
    const std::string field = "collision.obstacles[" + std::to_string(k) + "]";
    check::Finite(o.X_PS.matrix(), field + ".pose");
    check::Rotation(o.X_PS.linear(), field + ".pose");
    if (o.link) CheckFrame(skeleton, *o.link, field + ".link");
    if (o.link && !o.shape.is_bounded()) {
      throw std::invalid_argument(field + ": a half space cannot be attached to a link");
    }
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    double r = std::numeric_limits<double>::infinity();
    if (o.shape.is_bounded()) BoundingSphere(o.shape, o.X_PS, &c, &r);
    obstacle_p_PC_.push_back(c);
    obstacle_radius_.push_back(r);
  }
  // Names -> link entry or obstacle, for ignore_pairs.
  auto lookup = [&](const std::string& name, const std::string& field) -> std::pair<int, int> {
    if (auto i = model_->Find(name)) return {*i, -1};
    for (size_t k = 0; k < options_.obstacles.size(); ++k) {
      if (options_.obstacles[k].name == name) return {-1, static_cast<int>(k)};
    }
    if (skeleton.FindFrame(name)) return {-2, -1};  // a link without geometry: nothing to drop
    throw std::invalid_argument(field + ": unknown link or obstacle '" + name + "'");
  };
  std::vector<std::pair<std::pair<int, int>, std::pair<int, int>>> ignored;
  for (size_t k = 0; k < options_.ignore_pairs.size(); ++k) {
    const std::string field = "collision.ignore_pairs[" + std::to_string(k) + "]";
    ignored.push_back({lookup(options_.ignore_pairs[k].first, field),
                       lookup(options_.ignore_pairs[k].second, field)});
  }
  auto is_ignored = [&](std::pair<int, int> x, std::pair<int, int> y) {
    for (const auto& [p, q] : ignored) {
      if ((p == x && q == y) || (p == y && q == x)) return true;
    }
    return false;
  };
  if (options_.self) {
    for (const auto& [a, b] : allowed.CheckedPairs()) {
      if (!is_ignored({a, -1}, {b, -1})) pairs_.push_back({a, b, -1});
    }
  }
  for (int k = 0; k < static_cast<int>(options_.obstacles.size()); ++k) {
    const auto& o = options_.obstacles[k];
    for (int a = 0; a < n; ++a) {
      if (o.link && model_->link(a).frame == *o.link) continue;
      if (!is_ignored({a, -1}, {-1, k})) pairs_.push_back({a, -1, k});
    }
  }
  if (pairs_.empty()) throw std::invalid_argument("collision: no pair left to check");
}

Eigen::Isometry3d CollisionGoal::ObstaclePose(const Kinematics& kin, int k) const {
  const auto& o = options_.obstacles[k];
  return o.link ? Eigen::Isometry3d(kin.FramePose(*o.link) * o.X_PS) : o.X_PS;
}

DistanceResult CollisionGoal::PairDistance(const Kinematics& kin, int i) const {
  const CollisionPair& p = pairs_[i];
  if (p.b >= 0) return LinkDistance(*model_, p.a, p.b, kin);
  return LinkShapeDistance(*model_, p.a, kin, options_.obstacles[p.obstacle].shape,
                           ObstaclePose(kin, p.obstacle));
}

double CollisionGoal::LowerBound(const Kinematics& kin, int i) const {
  const CollisionPair& p = pairs_[i];
  const LinkGeometry& ga = model_->link(p.a);
  const Eigen::Vector3d c_a = kin.PointPosition(ga.frame, ga.p_LC);
  if (p.b >= 0) {
    const LinkGeometry& gb = model_->link(p.b);
    return (kin.PointPosition(gb.frame, gb.p_LC) - c_a).norm() - ga.bounding_radius -
           gb.bounding_radius;
  }
  const auto& o = options_.obstacles[p.obstacle];
  if (o.shape.is_bounded()) {
    const Eigen::Vector3d c_o =
        o.link ? Eigen::Vector3d(kin.FramePose(*o.link) * obstacle_p_PC_[p.obstacle])
               : obstacle_p_PC_[p.obstacle];
    return (c_o - c_a).norm() - ga.bounding_radius - obstacle_radius_[p.obstacle];
  }
  const Eigen::Isometry3d X_WO = ObstaclePose(kin, p.obstacle);
  return X_WO.linear().col(2).dot(c_a - X_WO.translation()) - ga.bounding_radius;
}

void CollisionGoal::Evaluate(const Kinematics& kin, Eigen::Ref<Eigen::VectorXd> r,
                             Eigen::Ref<Eigen::MatrixXd>* J) const {
  const double m = options_.margin, b = options_.smoothing;
  const double reach = m + b;
  for (int i = 0; i < num_residuals(); ++i) {
    const CollisionPair& p = pairs_[i];
    const LinkGeometry& ga = model_->link(p.a);
    // Broad phase: bounding spheres (or sphere height over a half space) beyond m + b.
    if (LowerBound(kin, i) >= reach) {
      r[i] = 0.0;
      continue;
    }
    // Narrow phase, stopped early once the distance is proven ≥ m + b (r = 0 there).
    DistanceResult d;
    if (p.b >= 0) {
      if (!LinkDistanceBelow(*model_, p.a, p.b, kin, reach, &d)) {
        r[i] = 0.0;
        continue;
      }
    } else {
      d = PairDistance(kin, i);
    }
    double dh = 0.0;
    r[i] = Hinge(m - d.distance, b, &dh);
    if (!J || dh == 0.0) continue;
    // ∂r/∂θ = −h' nᵀ (J_pB − J_pA).
    if (p.b >= 0) {
      AddProjectedRelativeJacobian(kin, model_->link(p.b).frame, d.p_WB, ga.frame, d.p_WA, d.n_W,
                                   J->row(i), -dh);
    } else {
      const auto& o = options_.obstacles[p.obstacle];
      if (o.link) {
        AddProjectedRelativeJacobian(kin, *o.link, d.p_WB, ga.frame, d.p_WA, d.n_W, J->row(i),
                                     -dh);
      } else {
        AddProjectedPointJacobian(kin, ga.frame, d.p_WA, d.n_W, J->row(i), dh);
      }
    }
  }
}

GoalError CollisionGoal::ErrorOf(const Eigen::Ref<const Eigen::VectorXd>& r) const {
  const double b = options_.smoothing;
  double worst = 0.0;
  for (int i = 0; i < r.size(); ++i) {
    if (!(r[i] > 0.0)) continue;
    // Inverse of h on its positive part.
    const double s = r[i] >= b ? r[i] : 2.0 * std::sqrt(b * r[i]) - b;
    worst = std::max(worst, s);
  }
  GoalError e;
  e.position = worst;
  return e;
}

bool CollisionGoal::AppendFrames(std::vector<FrameId>* frames) const {
  for (const auto& g : model_->links()) frames->push_back(g.frame);
  for (const auto& o : options_.obstacles) {
    if (o.link) frames->push_back(*o.link);
  }
  return true;
}

std::string CollisionGoal::PairName(int i) const {
  const CollisionPair& p = pairs_.at(i);
  return model_->link(p.a).link + " / " +
         (p.b >= 0 ? model_->link(p.b).link : options_.obstacles[p.obstacle].name);
}

CollisionSummary CollisionGoal::Closest(const Kinematics& kin) const {
  CollisionSummary s;
  s.num_pairs = num_residuals();
  for (int i = 0; i < num_residuals(); ++i) {
    if (s.pair >= 0 && LowerBound(kin, i) >= s.distance) continue;
    const DistanceResult d = PairDistance(kin, i);
    if (d.distance < s.distance || s.pair < 0) {
      s.distance = d.distance;
      s.p_WA = d.p_WA;
      s.p_WB = d.p_WB;
      s.pair = i;
      const CollisionPair& p = pairs_[i];
      s.a = model_->link(p.a).link;
      s.b = p.b >= 0 ? model_->link(p.b).link : options_.obstacles[p.obstacle].name;
    }
  }
  return s;
}

}  // namespace ikopt
