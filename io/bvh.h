// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// BVH (Biovision Hierarchy) motion files: reader and writer of a Motion (character/motion.h).
//
// Written for ikopt: no BVH library is kept as a dependency (the format is small, and the
// readers we looked at either recurse without bound, crash on malformed input or drop the
// channel order), so this file is the whole implementation.
//
// Format (as read and written here):
//   HIERARCHY
//   ROOT <name> { OFFSET x y z  CHANNELS n <ch>...  (JOINT <name> {...})*  (End Site { OFFSET x y z
//   })? } MOTION Frames: <N> Frame Time: <seconds> N lines of numbers, one value per channel,
//   channels in the order the joints appear in the hierarchy and, within a joint, in the order of
//   its CHANNELS line.
// Channel names are Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation (any order,
// any subset, on any joint; matched case-insensitively). Several ROOTs are accepted.
//
// Semantics: BVH joints, OFFSETs, CHANNELS and End Sites are a Motion's joints, offset_m,
// channels and end_m (character/motion.h states the frames they define). Angles in the file are
// degrees.
//
// Units: a Motion is SI (metres, radians). Lengths are
// multiplied by BvhReadOptions::length_scale when read and divided by Motion::length_scale when
// written. The CMU motion-capture database uses 1 unit = (1/0.45) inch (its FAQ), i.e.
// kCmuLengthScale = (1/0.45) · 2.54/100 m ≈ 0.0564444 m; BvhReadOptions::Cmu() selects it.
// Files of unknown origin: the default scale is 1 (file units taken as metres).
//
// Errors: ReadBvh* return Expected<Motion> whose message is "<file>:<line>: <what>", e.g.
// "131_01.bvh:190: frame 2: expected 96 values, found 95". Malformed input never crashes and
// never recurses: the hierarchy is parsed iteratively with a nesting limit.
//
// Thread-safety: all functions are reentrant; they share no state.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "character/motion.h"
#include "common/expected.h"

namespace ikopt {

/// CMU database length unit in metres: (1/0.45) inch = (1/0.45) · 0.0254 m ≈ 0.0564444 m.
inline constexpr double kCmuLengthScale = (1.0 / 0.45) * 2.54 / 100.0;

/// Reader options.
struct BvhReadOptions {
  /// Metres per file length unit, applied to OFFSETs, End Sites and position channels when read.
  /// Must be finite and > 0. 1 by default; use Cmu() (kCmuLengthScale) for CMU files.
  double length_scale = 1.0;
  /// Maximal nesting depth of the hierarchy (ROOT is depth 1); deeper files are rejected.
  int max_depth = 1000;

  /// Options for the CMU motion-capture database (length_scale = kCmuLengthScale).
  static BvhReadOptions Cmu() {
    BvhReadOptions o;
    o.length_scale = kCmuLengthScale;
    return o;
  }
};

/// Reads a BVH file. Errors (unreadable file, syntax, wrong number of values on a frame line,
/// non-numeric, NaN or infinite values, missing MOTION, truncated file, unknown keyword or
/// channel, frame count mismatch, nesting deeper than max_depth, duplicate joint names) are
/// returned as "<path>:<line>: <what>". Bad options (length_scale not finite and > 0, max_depth
/// < 1) are reported the same way (line 0) rather than thrown.
Expected<Motion> ReadBvhFile(const std::string& path, const BvhReadOptions& options = {});
/// Reads BVH text; `source_name` stands for the file name in messages.
Expected<Motion> ReadBvhString(const std::string& text, const std::string& source_name,
                               const BvhReadOptions& options = {});

/// Writer options.
struct BvhWriteOptions {
  /// Significant digits of every number written (1..17). 15 keeps read → write → read exact to
  /// about 1e-15 relative while printing values such as 1.24777 as written.
  int significant_digits = 15;
};

/// BVH text of a clip: the same hierarchy and channels; lengths divided by clip.length_scale and
/// angles converted to degrees. Throws std::invalid_argument if ValidateMotion fails or the
/// options are out of range.
std::string WriteBvhString(const Motion& clip, const BvhWriteOptions& options = {});
/// Writes WriteBvhString(clip) to `path`. Returns true, or an error naming the path if the file
/// cannot be written. Throws std::invalid_argument as WriteBvhString.
Expected<bool> WriteBvhFile(const Motion& clip, const std::string& path,
                            const BvhWriteOptions& options = {});

}  // namespace ikopt
