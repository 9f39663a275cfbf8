// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Closed-form inverse kinematics of a planar two-link arm, and the matching Skeleton.
//
// The arm: joint 1 at the origin, link 1 of length L1, joint 2, link 2 of length L2, tip. Both
// joints rotate about z; angles in radians, counter-clockwise positive, θ2 relative to link 1:
//   x = L1 cos θ1 + L2 cos(θ1 + θ2),   y = L1 sin θ1 + L2 sin(θ1 + θ2).
// Inverse by the cosine rule: with r² = x² + y²,
//   cos θ2 = (r² − L1² − L2²) / (2 L1 L2),   sin θ2 = ±√(1 − cos² θ2),
//   θ1 = atan2(y, x) − atan2(L2 sin θ2, L1 + L2 cos θ2).
// sin θ2 is computed as √(((L1+L2)² − r²)(r² − (L1−L2)²)) / (2 L1 L2) (factored, so accurate near
// the workspace boundary). Both elbow branches are returned; the target is reachable iff
// |L1 − L2| ≤ r ≤ L1 + L2 (within a relative tolerance).
//
// Used as an exact oracle by the solver tests. Thread-safe (pure functions).
#pragma once

#include <Eigen/Core>
#include <array>

#include "skeleton/skeleton.h"

namespace ikopt {

/// Outcome of SolveTwoLink.
enum class TwoLinkStatus {
  kTwoSolutions,  ///< |L1 − L2| < r < L1 + L2: two distinct elbow branches
  kOneSolution,   ///< r = L1 + L2 (stretched) or r = |L1 − L2| > 0 (folded): branches coincide
  kTooFar,        ///< r > L1 + L2: unreachable; branches hold the stretched arm aimed at it
  kTooClose,      ///< r < |L1 − L2|: unreachable; branches hold the folded arm aimed at it
  kDegenerate,    ///< r = 0 and L1 = L2: every θ1 with θ2 = π reaches it; θ1 = 0 returned
};

/// "two_solutions", "one_solution", "too_far", "too_close", "degenerate".
const char* TwoLinkStatusName(TwoLinkStatus status);

/// Joint angles of the arm, radians, each wrapped to (−π, π].
struct TwoLinkAngles {
  double theta1 = 0.0;
  double theta2 = 0.0;
};

/// Result of SolveTwoLink.
struct TwoLinkSolution {
  TwoLinkStatus status = TwoLinkStatus::kTwoSolutions;
  /// branches[0]: θ2 ≥ 0 (elbow bent counter-clockwise), branches[1]: θ2 ≤ 0. Equal (up to
  /// the tolerance) for kOneSolution. For unreachable targets both hold the closest pose (the arm
  /// fully stretched, or fully folded, pointing at the target), i.e. the best-effort answer.
  std::array<TwoLinkAngles, 2> branches;
  /// True for kTwoSolutions, kOneSolution and kDegenerate (the target is reached).
  bool reachable() const {
    return status == TwoLinkStatus::kTwoSolutions || status == TwoLinkStatus::kOneSolution ||
           status == TwoLinkStatus::kDegenerate;
  }
};

/// Tip position (x, y) of the arm at (θ1, θ2), metres. Throws like SolveTwoLink on bad lengths.
Eigen::Vector2d TwoLinkForward(double L1, double L2, const TwoLinkAngles& angles);

/// Closed-form IK for target p = (x, y) in the arm's base frame, metres.
/// `relative_tolerance`: r within relative_tolerance · (L1 + L2) of a workspace bound counts as
/// on it (default 1e-12, so targets computed by FK at the boundary are reachable).
/// Throws std::invalid_argument naming "L1", "L2", "target" or "relative_tolerance" if a length
/// is not finite and > 0, the target is not finite, or the tolerance is not finite and >= 0.
TwoLinkSolution SolveTwoLink(double L1, double L2, const Eigen::Vector2d& target,
                             double relative_tolerance = 1e-12);

/// A Skeleton of the planar two-link arm: links "base", "link1", "link2"; continuous
/// (unbounded) joints "joint1" (base → link1, at the origin) and "joint2" (link1 → link2, at
/// (L1, 0, 0) in link1), both about z; user frame "tip" at (L2, 0, 0) in link2. DOF order
/// (θ1, θ2), matching TwoLinkAngles. Throws std::invalid_argument naming "L1" or "L2" if a
/// length is not finite and > 0.
Skeleton MakePlanarTwoLinkSkeleton(double L1, double L2);

}  // namespace ikopt
