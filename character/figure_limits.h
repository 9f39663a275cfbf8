// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Joint limits of a figure: per joint and channel, [lower, upper] in SI (rad for rotation
// channels, m for position channels), in the channel's own terms (the Euler angle of the clip,
// not an anatomical angle). They become bounds on the channel DOF of the figure's skeleton
// (character/figure.h), which the solvers enforce as bounds, never by clamping. A limits file
// (io/bvh_limits.h) is read into this type, with an optional collision radius per bone
// (character/bone_capsules.h).
//
// Thread-safety: plain data; ApplyFigureLimits is reentrant.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "character/figure.h"
#include "constraints/joint_bounds.h"

namespace ikopt {

/// The limits of one channel, SI (rad or m); ±infinity where unbounded.
struct ChannelLimit {
  std::string joint;
  MotionChannel channel = MotionChannel::kXrotation;
  double lower = 0.0;
  double upper = 0.0;
};

/// The limits of a figure.
struct FigureLimits {
  std::vector<ChannelLimit> limits;
  /// Capsule radius per bone (joint name → m, ≥ 0; 0: the bone carries no capsule), a limits
  /// file's "radius"; bones not named get character/bone_capsules.h's default. Not a bound:
  /// ApplyFigureLimits ignores it.
  std::map<std::string, double> bone_radius_m;
  std::string comment;  ///< free text (a limits file's "comment")
};

/// Applies the limits to bounds of the figure's skeleton (`figure.skeleton`, made from the clip
/// the limits were checked against): bounds of the DOF "<joint>_<channel>". Throws
/// std::invalid_argument if bounds or figure.skeleton is null, or a limit names a DOF the
/// skeleton lacks (a skeleton of another clip).
void ApplyFigureLimits(const FigureLimits& limits, const FigureSkeleton& figure,
                       JointBounds* bounds);

}  // namespace ikopt
