// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Retarget map files: the JSON form of a RetargetMap (character/retarget_spec.h), as read by
// `ikopt retarget --map MAP.json`. The format is the contract in docs/retarget.md; in short:
//
//   {
//     "bvh_scale": "cmu", "bvh_up": [0, 1, 0], "bvh_forward": [0, 0, 1],
//     "robot_root": "pelvis", "scale": "auto",
//     "rest_pose": {"left_elbow_joint": 0.0},
//     "max_joint_speed": 10,
//     "contacts": {"height_on": 0.03, ...},  "release_frames": 6,
//     "smoothness_weight": 1e-3, "posture_weight": 1e-5,
//     "solver": {"name": "default", "max_iterations": 30, "max_refine_iterations": 30,
//                "priorities": "lexicographic", "position_tolerance": 1e-3},
//     "links": [
//       {"robot": "pelvis", "bvh": "Hips", "position_weight": 1, "orientation_weight": 1},
//       {"robot": "left_ankle_link", "bvh": "LeftAnkle", "point": [0, 0, -0.07],
//        "orientation_weight": 0.5, "contact": true, "floor_points": [[0.15, 0, -0.07]]}]
//   }
// Unknown keys are errors; JSON comments are allowed. Errors name the file, the line and the
// JSON path ("h1.json:14: links[2].point: expected 3 numbers"). Link, bone and joint names are
// checked later, against the models (RetargetClip), with the same file:line prefix.
//
// Thread-safety: reentrant.
#pragma once

#include <string>

#include "character/retarget_spec.h"
#include "common/expected.h"

namespace ikopt {

/// Parses retarget-map text; `source_name` stands for the file name in messages.
Expected<RetargetMap> ParseRetargetMap(const std::string& json_text,
                                       const std::string& source_name);
/// Reads a retarget map file (errors name the path).
Expected<RetargetMap> ReadRetargetMapFile(const std::string& path);

}  // namespace ikopt
