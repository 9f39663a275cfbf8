// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Segment-mass tables: which share of the body mass each bone of a figure carries and where
// along the bone (character/figure_masses.h). Bone names are data, not code: the table for CMU
// figures (de Leva 1996 on CMU bone names) is data/masses/de_leva_cmu.json, compiled into the
// library as the default; `ikopt animate --masses FILE` reads another.
//
// Format (JSON; // and /* */ comments allowed; unknown keys are errors):
//   {"comment": "free text",
//    "segments": [{"joint": "LeftHip", "mass_fraction": 0.1416, "com_fraction": 0.4095,
//                  "segment": "thigh"}, ...]}
// joint: a BVH joint name (matched exactly; a name the clip lacks is simply unused);
// mass_fraction: share of the total body mass, in [0, 1]; com_fraction: position of the mass
// along the bone, 0 = at the joint, 1 = at the bone's end, in [0, 1]; segment: optional label
// for reports. The fractions sum to at most 1 (the rest is spread over unlisted bones by
// length); a joint listed twice is an error. Errors name file, line and field
// ("masses.json:7: segments[3].mass_fraction: must be in [0, 1]").
//
// Thread-safety: reentrant; DefaultSegmentMassTable is initialised once (thread-safe static).
#pragma once

#include <string>
#include <vector>

#include "character/figure_masses.h"
#include "common/expected.h"

namespace ikopt {

/// Parses mass-table text; `source_name` stands for the file name in messages.
Expected<std::vector<SegmentMass>> ParseSegmentMassTable(const std::string& json_text,
                                                         const std::string& source_name);
/// Reads a mass-table file (errors name the path).
Expected<std::vector<SegmentMass>> ReadSegmentMassTableFile(const std::string& path);

/// The embedded default table: data/masses/de_leva_cmu.json (de Leva 1996, male, on the bone
/// names of the CMU database's BVH conversions). Throws std::logic_error if the embedded text
/// does not parse (a build defect; tests/character_mass_test.cc checks it).
const std::vector<SegmentMass>& DefaultSegmentMassTable();
/// The name the embedded default table goes by in messages and reports.
inline constexpr const char* kDefaultSegmentMassTableName =
    "data/masses/de_leva_cmu.json (embedded)";
/// The embedded text of data/masses/de_leva_cmu.json.
const char* DefaultSegmentMassTableJson();

}  // namespace ikopt
