// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// FrameGoal: what the goals on one frame F of a skeleton share (PositionGoal, AimGoal, LineGoal,
// PlaneGoal, HalfSpaceGoal, DirectionGoal, OrientationGoal, PoseGoal, VectorPairOrientationGoal):
// the frame, checked once when the goal is made, and the promise that F is the only frame the
// goal reads (AppendFrames: the solvers run forward kinematics only up to the frames the terms
// need). What a goal measures in F (a point p_FQ, an axis a_F, an offset X_FE) stays with the
// goal and is documented in its header.
//
// Thread-safety: immutable, like every Objective.
#pragma once

#include <string>
#include <vector>

#include "objectives/objective.h"

namespace ikopt {

class FrameGoal : public Objective {
 public:
  /// The frame F the goal is on.
  FrameId frame() const { return frame_; }
  /// Appends F: the pose of F is all the goal reads.
  bool AppendFrames(std::vector<FrameId>* frames) const final {
    frames->push_back(frame_);
    return true;
  }

 protected:
  /// Throws std::invalid_argument naming `field` (e.g. "position.frame") unless `frame` is a
  /// frame of `skeleton`.
  FrameGoal(const Skeleton& skeleton, FrameId frame, const std::string& field);

 private:
  FrameId frame_;
};

}  // namespace ikopt
