// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// FigureSkeleton: the Skeleton of a clip's hierarchy (character/motion.h), with the map between
// the clip's channels and the skeleton's DOF, so that a frame of the clip is a configuration θ
// and back.
//
// Each joint J of the clip becomes a link named J and a joint named J from its parent's link (or
// the world link) to it, with X_PJ = T(offset_m). Its channels become, in order except that
// position channels are moved ahead of rotation channels (they act along the parent's axes,
// see character/motion.h): no channel → kFixed; three rotations → kBall; three positions and
// three rotations → kFloating; anything else → kChannels. DOF names are "<joint>_<channel>",
// e.g. "Hips_Zrotation"; all DOF are unbounded (character/figure_limits.h adds limits). The DOF
// value equals the channel value in SI (metres or radians), so the link frame of J is exactly
// the joint frame of J. End points become user frames "<joint>" + end_suffix on J's link.
//
// Thread-safety: a FigureSkeleton is immutable after construction; share freely.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "character/motion.h"
#include "skeleton/skeleton.h"

namespace ikopt {

/// Options of the conversion to a Skeleton.
struct FigureSkeletonOptions {
  /// Name of the fixed world link every root hangs from (must not be a joint name).
  std::string world_link = "world";
  /// End points become user frames "<joint>" + end_suffix on the joint's link.
  std::string end_suffix = "_end";
};

/// A Skeleton made from a clip's hierarchy, with the map between channels and DOF.
struct FigureSkeleton {
  std::shared_ptr<const Skeleton> skeleton;
  /// dof_of_channel[c] = DOF index of clip channel (values column) c; size num_channels.
  std::vector<int> dof_of_channel;
  /// channel_of_dof[i] = clip channel of DOF i; size skeleton->num_dofs().
  std::vector<int> channel_of_dof;

  /// The configuration θ (size num_dofs) of frame `frame` of `clip`: θ[dof_of_channel[c]] =
  /// values(frame, c). Throws std::invalid_argument if frame is out of range or the clip's
  /// channel count differs.
  Eigen::VectorXd FrameConfiguration(const Motion& clip, int frame) const;
  /// Writes θ back into row `frame` of clip->values (inverse of FrameConfiguration). Throws
  /// std::invalid_argument on a null clip, a frame out of range or a size mismatch.
  void SetFrameConfiguration(const Eigen::VectorXd& q, int frame, Motion* clip) const;
};

/// Builds the Skeleton of a clip (see the file comment). Throws std::invalid_argument if the
/// clip is inconsistent (ValidateMotion) or a name clashes (world_link equal to a joint name, an
/// end frame name equal to a joint name).
FigureSkeleton MakeFigureSkeleton(const Motion& clip, const FigureSkeletonOptions& options = {});

/// The same Skeleton with masses on its links: link_inertials[i] is the inertial of joint i's
/// link (clip.joints order); empty = all massless, as above. Throws as above, and if
/// link_inertials is neither empty nor of size clip.num_joints().
FigureSkeleton MakeFigureSkeleton(const Motion& clip, const FigureSkeletonOptions& options,
                                  const std::vector<Inertial>& link_inertials);

}  // namespace ikopt
