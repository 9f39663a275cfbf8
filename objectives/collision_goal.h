// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// CollisionGoal: keeps links apart from each other (self pairs) and from obstacles, by a margin.
//
// Pairs: every self pair (a, b) of link entries of the CollisionModel that the
// AllowedCollisionMatrix leaves checked (when `self` is on), and every (link, obstacle) pair
// except an obstacle and the link it is attached to. ignore_pairs names pairs (link or obstacle
// names) to drop as well. One residual per pair, fixed at construction.
//
// Residual of a pair with signed distance d (collision/link_distance.h, m; minimum over the
// shapes of the two links), margin m ≥ 0 and smoothing band b > 0, s = m − d:
//   r = h(s),  h(s) = 0                 for s ≤ −b   (d ≥ m + b: zero, zero gradient)
//              h(s) = (s + b)² / (4 b)  for −b < s < b
//              h(s) = s                 for s ≥ b    (d ≤ m − b: the margin's violation)
// h is C¹ (a Huber-like hinge). Jacobian: ∂r/∂θ = −h'(s) n_Wᵀ (J_pB − J_pA), with n_W the unit
// normal from A to B and J_pA, J_pB the point Jacobians of the witness points as points fixed
// in their links (objectives/jacobian_ops.h); a world obstacle has J_p = 0. The gradient is
// exact where the witness points are unique (away from parallel faces and from the switch
// between the closest shapes of a multi-shape link), the usual limit of distance-based IK.
//
// Broad phase: a pair whose bounding spheres are at least m + b apart gets r = 0 without a
// narrow-phase query. Half-space obstacles use the sphere's height above the plane. Self pairs
// then go through collision/link_distance.h LinkDistanceBelow with the cutoff m + b: shape pairs
// of multi-shape links are culled by their own spheres, and GJK stops as soon as its lower
// bound proves d ≥ m + b. Both only skip work whose residual is 0: r and J are those of the
// full query.
//
// Hard form (Problem::AddHardGoal, NLopt SLSQP): |r_i| ≤ tol per pair, an inequality since
// r ≥ 0. With tol = ExactMarginTolerance() = h(0) = b/4 it is exactly d ≥ m for every pair (h
// increases strictly on s > −b); a smaller tol asks for more clearance (up to m + b).
//
// ErrorOf: GoalError::position = max over pairs of max(0, m − d) (m), recovered from r by the
// inverse of h, so "satisfied within tol" means every checked distance is ≥ m − tol.
//
// Thread-safety: immutable; the model is shared read-only.
#pragma once

#include <Eigen/Geometry>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "collision/allowed_pairs.h"
#include "collision/collision_model.h"
#include "collision/distance.h"
#include "objectives/objective.h"

namespace ikopt {

struct CollisionObstacle {
  std::string name;
  Shape shape;
  /// Pose of the shape frame S in the world, or in `link`'s frame if set (m).
  Eigen::Isometry3d X_PS = Eigen::Isometry3d::Identity();
  std::optional<FrameId> link;  ///< attached to (moves with) this link; world-fixed if unset
};

struct CollisionGoalOptions {
  bool self = true;          ///< check self pairs
  double margin = 0.01;      ///< m, ≥ 0
  double smoothing = 0.005;  ///< m, > 0: the band b of h
  std::vector<CollisionObstacle> obstacles;
  /// Pairs to drop, by link or obstacle name (each name must exist).
  std::vector<std::pair<std::string, std::string>> ignore_pairs;
};

/// One checked pair: link entry a against link entry b, or against obstacle `obstacle`.
struct CollisionPair {
  int a = -1;
  int b = -1;         ///< link entry, or -1
  int obstacle = -1;  ///< obstacle index, or -1
};

/// The closest pair at a configuration.
struct CollisionSummary {
  std::string a, b;  ///< names (link or obstacle)
  double distance = std::numeric_limits<double>::infinity();  ///< m, signed
  Eigen::Vector3d p_WA = Eigen::Vector3d::Zero();  ///< witness on a, world, m
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();  ///< witness on b, world, m
  int pair = -1;  ///< index of the pair (-1: no pair)
  int num_pairs = 0;
};

class CollisionGoal final : public Objective {
 public:
  /// Throws std::invalid_argument naming the field: margin < 0 or not finite, smoothing ≤ 0,
  /// an obstacle with a non-finite pose, unknown link, or a half space attached to a link;
  /// an unknown name in ignore_pairs; no pair left to check; a model not bound to `skeleton`.
  CollisionGoal(const Skeleton& skeleton, std::shared_ptr<const CollisionModel> model,
                const AllowedCollisionMatrix& allowed, CollisionGoalOptions options);

  std::string type() const override { return "collision"; }
  int num_residuals() const override { return static_cast<int>(pairs_.size()); }
  void Evaluate(const Kinematics& kin, Eigen::Ref<Eigen::VectorXd> r,
                Eigen::Ref<Eigen::MatrixXd>* J) const override;
  GoalError ErrorOf(const Eigen::Ref<const Eigen::VectorXd>& r) const override;
  bool AppendFrames(std::vector<FrameId>* frames) const override;

  const std::vector<CollisionPair>& pairs() const { return pairs_; }
  const CollisionModel& model() const { return *model_; }
  const CollisionGoalOptions& options() const { return options_; }
  /// "link_a / link_b" or "link_a / obstacle".
  std::string PairName(int i) const;
  /// Signed distance of pair i at kin (narrow phase always; witnesses and normal).
  DistanceResult PairDistance(const Kinematics& kin, int i) const;
  /// The closest checked pair at kin, exact: a pair whose bounding-sphere lower bound is not
  /// below the best distance so far cannot be closer and skips the narrow phase (ties keep the
  /// first pair in pair order, as a full scan would).
  CollisionSummary Closest(const Kinematics& kin) const;

  /// The hard-goal tolerance under which |r| ≤ tol means exactly d ≥ margin: h(0) = b/4.
  double ExactMarginTolerance() const { return 0.25 * options_.smoothing; }

  /// The hinge h and its derivative (exposed for tests).
  static double Hinge(double s, double band, double* derivative = nullptr);

 private:
  Eigen::Isometry3d ObstaclePose(const Kinematics& kin, int obstacle) const;
  // A lower bound of pair i's signed distance from the bounding spheres (m).
  double LowerBound(const Kinematics& kin, int i) const;
  std::shared_ptr<const CollisionModel> model_;
  CollisionGoalOptions options_;
  std::vector<CollisionPair> pairs_;
  std::vector<Eigen::Vector3d> obstacle_p_PC_;  // bounding sphere centre in the parent frame
  std::vector<double> obstacle_radius_;
};

}  // namespace ikopt
