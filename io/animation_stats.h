// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// The per-frame statistics file of a motion edit (`ikopt animate --stats FILE.csv`): CSV with
// one header row and one row per edited frame:
//   frame,solve_us,solve_cpu_us,iterations,status,solver_status,<goal name>...,
//   max_joint_velocity,max_velocity_joint,root_speed,reason
// Goal columns hold the goal's error at the solution (m, rad, or |r| for preferences; see
// AnimationFrameStats in character/motion_edit.h), empty where the goal was inactive; numbers
// with 6 significant digits, non-finite numbers empty; fields with commas, quotes or line
// breaks quoted (line breaks become spaces).
//
// Thread-safety: reentrant.
#pragma once

#include <string>

#include "character/motion_edit.h"

namespace ikopt {

/// The CSV text of `result`'s per-frame statistics (see the file comment).
std::string AnimationStatsCsv(const AnimationResult& result);

}  // namespace ikopt
