// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// The viewer's JavaScript bundle (viewer/, built by scripts/build-viewer with esbuild), embedded
// into the program at configure time (cmake/embed_viewer.cmake writes the definition). A build
// without Node has no bundle: ViewerBundleAvailable() is false and the text is empty.
#pragma once

#include <cstddef>
#include <string>

namespace ikopt::cli {

/// True if the bundle was found when the build was configured.
bool ViewerBundleAvailable();
/// The bundle (one minified script; "</script" never occurs in it).
const std::string& ViewerBundleText();
inline const char* ViewerBundle() { return ViewerBundleText().data(); }
inline std::size_t ViewerBundleSize() { return ViewerBundleText().size(); }

/// The one-line error of `ikopt view` / `ikopt serve` when the bundle is missing.
inline constexpr const char* kViewerMissingMessage =
    "the 3D viewer is not built into this ikopt (viewer/dist/viewer.js was missing when the "
    "build was configured: run bash scripts/build-viewer, which needs node and npm, then "
    "cmake again)";

}  // namespace ikopt::cli
