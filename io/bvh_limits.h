// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Limits files: joint limits for BVH figures (a BVH file has none), per joint and per channel,
// read into FigureLimits (character/figure_limits.h), which become bounds on the channel DOF of
// the figure skeleton, enforced by the solvers as bounds (never by clamping).
//
// Format (JSON; // and /* */ comments allowed):
//   {
//     "comment": "free text (also \"sources\", \"assumptions\": a string or an array of them)",
//     "LeftKnee":  {"Xrotation": [-5, 150], "Yrotation": [-30, 30]},
//     "Hips":      {"Yposition": [0.3, 1.2]},
//     "LeftElbow": {"Zrotation": [null, 150], "comment": "null: unbounded on that side"},
//     "Chest":     {"Xrotation": [-25, 40], "radius": 0.11}
//   }
// Every other top-level key is a joint of the BVH, every key inside it (but "comment" and
// "radius") one of its channels (Xposition ... Zrotation, matched exactly). Rotation limits are in DEGREES, as BVH
// angles are; position limits in metres (after the reader's length scale). [lower, upper] with
// lower ≤ upper; null is unbounded. Limits are given in the channel's own terms: the BVH Euler
// angle as written in the file, not an anatomical angle. "radius" (optional, metres after the
// length scale, ≥ 0; 0: no capsule) is the bone's collision-capsule radius
// (character/bone_capsules.h), read into FigureLimits::bone_radius_m.
//
// Errors are values naming file, line and key: an unknown joint ("limits.json:7: LeftKnie: no
// joint of that name in the BVH"), an unknown channel name, a channel the joint does not have, a
// value that is not [lower, upper] numbers, lower > upper, a radius that is not a number >= 0
// ("limits.json:9: Chest.radius: expected a number >= 0 (m)"); and, as in every JSON file (the layer
// io/json_document.h), a duplicate key, a number out of range, nesting beyond 100 levels.
//
// Thread-safety: reentrant.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "character/figure_limits.h"
#include "character/motion.h"
#include "common/expected.h"

namespace ikopt {

/// Parses limits-file text for `clip` (names are checked against its joints and channels);
/// `source_name` stands for the file name in messages.
Expected<FigureLimits> ParseBvhLimits(const std::string& json_text, const std::string& source_name,
                                      const Motion& clip);
/// Reads a limits file (errors name the path).
Expected<FigureLimits> ReadBvhLimitsFile(const std::string& path, const Motion& clip);

}  // namespace ikopt
