// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// The per-frame statistics file of a retarget (`ikopt retarget --stats FILE.csv`): CSV with one
// header row and one row per frame:
//   frame,solve_us,solve_cpu_us,iterations,status,
//   <link>:position_error,<link>:rotation_error (per map link, "robot<-bvh"),
//   <link>:contact_slide,<link>:lock_error (per contact link),
//   lowest_floor_point,max_speed_ratio,max_speed_dof, reason
// Units m and rad (RetargetFrameStats, character/retarget.h); numbers with 6 significant
// digits; empty where not applicable (a rotation error of a link without an orientation weight,
// a slide outside contacts). The timing columns differ from run to run; the rest do not.
//
// Thread-safety: reentrant.
#pragma once

#include <string>

#include "character/retarget.h"

namespace ikopt {

/// The CSV text of `result`'s per-frame statistics (see the file comment).
std::string RetargetStatsCsv(const RetargetResult& result);

}  // namespace ikopt
