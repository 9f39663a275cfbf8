// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Private to io/, never installed; nlohmann behind it.
//
// Readers of the option blocks several file formats share, worded once (on top of
// io/json_fields.h, same error convention: JsonFieldError{path, what}):
//   "priorities": "lexicographic" | "weighted"          (goal files, animate files, retarget maps)
//   "bvh_scale":  "cmu" | metres per BVH unit (> 0)      (animate files, retarget maps)
//   "contacts":   {"ground", "height_on", "height_off", "speed_on", "speed_off", "min_frames",
//                  "max_gap_frames"}                     (animate files, retarget maps)
//
// Thread-safety: reentrant.
#pragma once

#include <Eigen/Core>
#include <string>

#include "character/foot_contacts.h"
#include "io/json_fields.h"
#include "solver/solver_options.h"

namespace ikopt::option_fields {

/// "lexicographic" or "weighted".
Priorities PrioritiesField(const json_fields::Json& j, const std::string& path);
/// "cmu" (kCmuLengthScale, io/bvh.h) or a number > 0.
double BvhScaleField(const json_fields::Json& j, const std::string& path);
/// The contact-detection block: `defaults` overridden by the keys present; `up` is set on the
/// result; the whole is validated (ContactDetectionOptions::Validate) with the field's path.
ContactDetectionOptions ContactsField(const json_fields::Json& j, const std::string& path,
                                      ContactDetectionOptions defaults, const Eigen::Vector3d& up);

}  // namespace ikopt::option_fields
