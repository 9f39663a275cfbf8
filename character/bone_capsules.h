// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Bone capsules: collision geometry fitted to a BVH figure's skeleton, so that the collision
// goal (objectives/collision_goal.h) can keep one body part of a character out of another
// (`ikopt animate`, a "collision" goal; docs/collision.md, "Character figures").
//
// Geometry. A bone is the segment from a joint J's origin to one of its children's origins —
// a child joint C (the point offset_C, in J's frame) or J's End Site (end_J, in J's frame). A
// joint with several children has one capsule per child; a child at J's own origin (length 0,
// e.g. CMU's LHipJoint under Hips) gives none. Each capsule is placed in the link frame of J
// (character/figure.h: the link frame of J is J's joint frame), so it turns with J's channels:
//   core segment  p_J0 = 0  →  p_J1 = offset_C (or end_J),  length ℓ = |p_J1| (m)
//   X_JS          translation (p_J0 + p_J1)/2, rotation taking z of S onto p_J1/ℓ
//   radius r      the bone's radius from BoneCapsuleOptions::radius_m (a limits file's
//                 "radius", io/bvh_limits.h) if given, else max(min_radius_m,
//                 default_radius_fraction × ℓ); a given radius of 0 means: no capsule.
// All capsules of J use J's radius. SI units (m).
//
// Pairs (BoneCapsuleAllowedPairs). The pairs not checked are those of
// ComputeAllowedCollisions (collision/allowed_pairs.h: adjacent bones, rigidly welded ones)
// plus every pair closer than `clearance` in any of the reference poses (in `ikopt animate`:
// the source clip's poses over the edited range; clearance = the goal's margin + smoothing
// band, where its residual starts). Bones that touch in the figure's own pose — the hips and
// thighs, the spine segments, collars and neck at the chest, the forearm and the hand across
// a zero-length wrist bone — are one body there, as MoveIt's setup assistant disables pairs
// "in collision in the default pose"; and a pair the actor brings that close somewhere in the
// clip (a shank and the toe of a pointed foot, with capsules this rough) is the actor's own
// motion, not something the edit must undo. So the goal never moves a frame the edit leaves
// alone, and it keeps apart what the clip keeps apart (a hand from the torso). Measured on
// 131_01 (docs/collision.md): with the first frame alone as reference, adding the goal to
// plain foot locking changed 983 of 994 frames.
//
// Names come from the clip (joint names, End Sites "<joint>" + end_suffix); nothing here knows
// a particular skeleton.
//
// Thread-safety: pure functions; the model they return is immutable and shareable.
#pragma once

#include <Eigen/Core>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "character/figure.h"
#include "character/motion.h"
#include "collision/allowed_pairs.h"
#include "collision/collision_model.h"

namespace ikopt {

/// How the capsules are fitted.
struct BoneCapsuleOptions {
  /// Radius per bone (joint name → m, ≥ 0; 0: no capsule on that bone). Bones not named get
  /// the default below.
  std::map<std::string, double> radius_m;
  /// Default radius as a fraction of the bone length: 0.15 gives a 0.41 m thigh a 6 cm radius,
  /// a 0.24 m upper arm 3.6 cm. (A short spine segment gets a thin capsule by this rule; a
  /// limits file gives the torso its real girth.)
  double default_radius_fraction = 0.15;
  /// Smallest default radius (m): finger and toe bones of a few cm keep 1 cm.
  double min_radius_m = 0.01;
  /// Only these bones (joint names) carry capsules; empty: every bone.
  std::vector<std::string> bones;
};

/// One fitted capsule.
struct BoneCapsule {
  std::string bone;   ///< joint J (the link carrying the capsule)
  std::string child;  ///< child joint name, or the End Site frame "<J>" + end_suffix
  Eigen::Vector3d p_J1 = Eigen::Vector3d::Zero();  ///< far end of the core, in J, m
  double length = 0.0;                             ///< m
  double radius = 0.0;                             ///< m
  bool radius_given = false;  ///< from BoneCapsuleOptions::radius_m (else the default)
};

/// The capsules of a figure and the collision model made of them.
struct BoneCapsules {
  /// One link entry per bone with at least one capsule, named as the joint, in clip order.
  std::shared_ptr<const CollisionModel> model;
  std::vector<BoneCapsule> capsules;  ///< in clip order (joint, then its children, End Site last)
};

/// Fits the capsules to `figure`, the skeleton made from `clip` (MakeFigureSkeleton with
/// `end_suffix`). Throws std::invalid_argument naming the field: a radius that is negative or
/// not finite ("radius_m.<bone>"), a bone in radius_m or bones that is not a joint of the clip,
/// default_radius_fraction or min_radius_m not finite and > 0, a figure not made from the clip.
/// The model may be empty (every bone of length 0, or every radius 0).
BoneCapsules MakeBoneCapsules(const Motion& clip, const FigureSkeleton& figure,
                              const BoneCapsuleOptions& options = {},
                              const std::string& end_suffix = "_end");

/// A pair left unchecked because it is closer than the clearance in a reference pose.
struct TouchingPair {
  std::string a, b;       ///< bone names (link entries of the model)
  double distance = 0.0;  ///< signed distance in the first reference pose below the clearance, m
  int pose = 0;           ///< index of that pose in q_references
};

/// The pair rule of the file comment: ComputeAllowedCollisions (adjacent, rigid; no sampling,
/// no default-pose rule),
/// then every remaining pair with signed distance < clearance in some pose of `q_references`
/// disabled as DisableReason::kUser (allowed_pairs.h has no reason of its own for it yet) and
/// listed in *touching if given. Throws std::invalid_argument if a pose has the wrong size or
/// is not finite, or clearance is not finite.
AllowedCollisionMatrix BoneCapsuleAllowedPairs(const Skeleton& skeleton,
                                               const CollisionModel& model,
                                               const std::vector<Eigen::VectorXd>& q_references,
                                               double clearance,
                                               std::vector<TouchingPair>* touching = nullptr);

}  // namespace ikopt
