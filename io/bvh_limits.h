// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Joint limits for BVH figures. A BVH file has none; a limits file gives them per joint and per
// channel, and they become bounds on the channel DOF of the BVH skeleton (io/bvh.h), enforced by
// the solvers as bounds (never by clamping).
//
// Format (JSON; // and /* */ comments allowed):
//   {
//     "comment": "free text (also \"sources\", \"assumptions\": a string or an array of them)",
//     "LeftKnee":  {"Xrotation": [-5, 150], "Yrotation": [-30, 30]},
//     "Hips":      {"Yposition": [0.3, 1.2]},
//     "LeftElbow": {"Zrotation": [null, 150], "comment": "null: unbounded on that side"}
//   }
// Every other top-level key is a joint of the BVH, every key inside it (but "comment") one of its
// channels (Xposition ... Zrotation, matched exactly). Rotation limits are in DEGREES, as BVH
// angles are; position limits in metres (after the reader's length scale). [lower, upper] with
// lower ≤ upper; null is unbounded. Limits are given in the channel's own terms: the BVH Euler
// angle as written in the file, not an anatomical angle.
//
// Errors are values naming file, line and key: an unknown joint ("limits.json:7: LeftKnie: no
// joint of that name in the BVH"), an unknown channel name, a channel the joint does not have, a
// value that is not [lower, upper] numbers, lower > upper; and, as in every JSON file (the layer
// io/json_document.h), a duplicate key, a number out of range, nesting beyond 100 levels.
//
// Thread-safety: reentrant.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "constraints/joint_bounds.h"
#include "io/bvh.h"
#include "io/expected.h"

namespace ikopt {

/// The limits of one channel, SI (rad or m); ±infinity where unbounded.
struct BvhChannelLimit {
  std::string joint;
  BvhChannel channel = BvhChannel::kXrotation;
  double lower = 0.0;
  double upper = 0.0;
};

/// A limits file in memory.
struct BvhLimits {
  std::vector<BvhChannelLimit> limits;
  std::string comment;  ///< the file's "comment" text (if any)
};

/// Parses limits-file text for `clip` (names are checked against its joints and channels);
/// `source_name` stands for the file name in messages.
Expected<BvhLimits> ParseBvhLimits(const std::string& json_text, const std::string& source_name,
                                   const BvhClip& clip);
/// Reads a limits file (errors name the path).
Expected<BvhLimits> ReadBvhLimitsFile(const std::string& path, const BvhClip& clip);

/// Applies the limits to bounds of the clip's skeleton (`bvh.skeleton`, made from the same clip):
/// bounds of the DOF "<joint>_<channel>". Throws std::invalid_argument if a limit names a DOF the
/// skeleton lacks (a skeleton of another clip).
void ApplyBvhLimits(const BvhLimits& limits, const BvhSkeleton& bvh, JointBounds* bounds);

}  // namespace ikopt
