// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// AllowedCollisionMatrix: which pairs of links of a CollisionModel are NOT checked for self
// collision, each with the reason it was disabled (the first reason given is kept):
//   adjacent  the two links are joined by a moving joint (parent–child; links rigidly fixed to
//             either side count as that side)
//   rigid     the two links are welded together by fixed joints (one rigid body)
//   default   in collision (d < 0) at the default configuration: every DOF at 0 where 0 is
//             within its limits, else at the middle of its limits (the finite bound if only one
//             is finite) — MoveIt's default state and its setup assistant's "default" rule: a
//             pair that overlaps in the model's own reference pose is an artefact of approximate
//             geometry (e.g. the iiwa14 primitives' link_5 / link_7), and checking it would push
//             every answer away from that pose
//   never     no collision (d < 0) in any of N random configurations within the limits
//   always    in collision in every one of the N configurations (as MoveIt's setup assistant)
//   srdf      an SRDF <disable_collisions> entry
//   user      an explicit ignore pair (goal file, API)
// Every other pair of link entries (a < b) is checked.
//
// Random configurations: DOF with finite limits uniform in [lower, upper], unbounded ones in
// [−π, π] (rotations) or [−1, 1] m (translations), from std::mt19937_64 seeded by `seed`, so the
// result is reproducible.
//
// Thread-safety: immutable after construction except through the Disable* calls.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "collision/collision_model.h"
#include "skeleton/skeleton.h"

namespace ikopt {

enum class DisableReason { kAdjacent, kRigid, kDefault, kNever, kAlways, kSrdf, kUser };

/// "adjacent", "rigid", "default", "never", "always", "srdf", "user".
const char* DisableReasonName(DisableReason reason);

struct DisabledPair {
  int a = -1, b = -1;  ///< link entries of the CollisionModel, a < b
  DisableReason reason = DisableReason::kUser;
};

class AllowedCollisionMatrix {
 public:
  AllowedCollisionMatrix() = default;
  explicit AllowedCollisionMatrix(int num_links) : num_links_(num_links) {}

  int num_links() const { return num_links_; }
  /// Disables pair (a, b) (order free). Keeps the first reason if already disabled. Throws
  /// std::invalid_argument for an index out of range or a == b.
  void Disable(int a, int b, DisableReason reason);
  std::optional<DisableReason> Reason(int a, int b) const;
  bool IsDisabled(int a, int b) const { return Reason(a, b).has_value(); }
  /// Disabled pairs in the order they were disabled.
  const std::vector<DisabledPair>& disabled() const { return disabled_; }
  /// Pairs (a < b) that remain checked, ascending.
  std::vector<std::pair<int, int>> CheckedPairs() const;

 private:
  int num_links_ = 0;
  std::vector<DisabledPair> disabled_;
};

struct AllowedPairOptions {
  bool adjacent = true;   ///< disable links joined by a moving joint
  bool rigid = true;      ///< disable links welded by fixed joints
  bool default_pose = true;  ///< disable links in collision at the default configuration
  /// Random configurations for never/always (0, the default: no sampling). Off by default:
  /// IK drives links into configurations random sampling rarely visits (on the Panda, 300
  /// samples disable 26 of its 42 non-adjacent link pairs as never), and a pair disabled as
  /// "never" is a collision the goal cannot see. Turn it on for speed, as MoveIt does.
  int samples = 0;
  std::uint64_t seed = 0;
};

/// The default configuration above (size num_dofs; SI units, radians).
Eigen::VectorXd DefaultConfiguration(const Skeleton& skeleton);

/// A pair disabled by DisableClosePairs: link entries a < b, its signed distance (m) in the
/// first pose where it was below the clearance, and that pose's index.
struct ClosePair {
  int a = -1, b = -1;
  double distance = 0.0;
  int pose = 0;
};

/// Disables, with `reason`, every pair `acm` still checks whose signed distance is below
/// `clearance` (m) in some configuration of `poses` (each of size num_dofs), poses in order.
/// Returns the pairs it disabled. The default-pose rule is this with the default configuration
/// and clearance 0; bone capsules use it with a clip's poses (character/bone_capsules.h).
std::vector<ClosePair> DisableClosePairs(const Skeleton& skeleton, const CollisionModel& model,
                                         const std::vector<Eigen::VectorXd>& poses,
                                         double clearance, DisableReason reason,
                                         AllowedCollisionMatrix* acm);

/// The topology, default-pose and sampling rules above, for a model bound to `skeleton`.
AllowedCollisionMatrix ComputeAllowedCollisions(const Skeleton& skeleton,
                                                const CollisionModel& model,
                                                const AllowedPairOptions& options = {});

}  // namespace ikopt
