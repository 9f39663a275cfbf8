// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Animate goal files: the JSON form of an AnimationSpec (character/motion_edit_spec.h), as read by
// `ikopt animate --goals FILE.json`. The format is the contract in docs/character.md; in short:
//
//   {
//     "bvh_scale": "cmu",            // metres per BVH unit: "cmu" (0.0564444) or a number; 1
//     "up": [0, 1, 0],               // world up of the BVH (default y)
//     "range": [0, 993],             // edited frames, inclusive (default: all; null = an end)
//     "contacts": {"height_on": 0.03, "height_off": 0.05, "speed_on": 0.3, "speed_off": 0.6,
//                  "min_frames": 6, "max_gap_frames": 2, "ground": null},
//     "locked_joints": ["LThumb", "RThumb"],  "lock_static_channels": true,
//     "body_mass_kg": 73,
//     "solver": {"name": "default", "max_iterations": 25, "step_tolerance": 1e-9,
//                "position_tolerance": 1e-4, "rotation_tolerance": 1e-3},
//     "goals": [
//       {"type": "foot_lock", "frame": "LeftToe", "weight": 1, "release_frames": 12},
//       {"type": "position", "frame": "RightWrist", "target": [0.3, 1.2, 0.5],
//        "frames": [100, 300], "ramp_frames": 20},
//       {"type": "aim", "frame": "Head", "axis": [0, 0, 1], "target": [0, 1.6, 3]},
//       {"type": "direction", "frame": "lhand", "axis": [0, 1, 0], "direction": [0, 1, 0]},
//       {"type": "balance", "feet": [{"frames": ["LeftAnkle", "LeftToe_end"], "half_width": 0.05},
//                                    {"frames": ["RightAnkle", "RightToe_end"]}]},
//       {"type": "posture", "weight": 1e-4, "stiffness": 1, "joints": {"Hips": 0.1}},
//       {"type": "smoothness", "weight": 1e-4, "reference": "previous+clip"}
//     ]
//   }
// Unknown keys are errors; JSON comments are allowed. Errors name the file, the line and the
// JSON path: "walk.json:14: goals[2].target: expected 3 numbers". Frame and joint names are
// checked later, against the clip (AnimateClip), with the same file:line prefix.
//
// Thread-safety: reentrant.
#pragma once

#include <string>

#include "character/motion_edit_spec.h"
#include "common/expected.h"

namespace ikopt {

/// Parses animate goal-file text; `source_name` stands for the file name in messages.
Expected<AnimationSpec> ParseAnimationSpec(const std::string& json_text,
                                           const std::string& source_name);
/// Reads an animate goal file (errors name the path).
Expected<AnimationSpec> ReadAnimationSpecFile(const std::string& path);

}  // namespace ikopt
