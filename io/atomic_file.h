// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// WriteFileAtomically: a file appears complete or not at all. The content is written to a
// temporary file in the destination's directory ("<path>.tmp-XXXXXX"), flushed, closed and then
// renamed over `path` (rename(2) is atomic within a file system). On any failure the temporary
// file is removed and `path` is left as it was (absent or with its old content).
//
// Used by `ikopt animate` so that an interrupted or failed run never leaves a half-written BVH,
// CSV or SVG behind.
//
// Thread-safety: reentrant (distinct temporary names per call).
#pragma once

#include <string>

#include "common/expected.h"

namespace ikopt {

/// Writes `content` to `path` atomically (see above). The error names the path and the reason.
Expected<bool> WriteFileAtomically(const std::string& path, const std::string& content);

}  // namespace ikopt
