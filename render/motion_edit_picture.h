// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// AnimationSvg: the `ikopt animate --svg` strip. For each chosen frame a column with the source
// pose (grey, dashed: "before") and the edited pose (blue: "after"), the goal targets of that
// frame as markers (red, labelled with the goal name) and the balance support polygon (green),
// in front and side views (render/stick_figure.h).
//
// Thread-safety: reentrant.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "character/motion.h"
#include "character/motion_edit.h"

namespace ikopt {

/// `count` frames evenly spread over the edited range of `result` (first and last included).
std::vector<int> DefaultAnimationSvgFrames(const AnimationResult& result, int count = 6);

/// The SVG strip of `frames` (each inside result's edited range) of `source` (the input clip)
/// and `result.clip` (its edit). `up` is the world up axis of the BVH. Throws
/// std::invalid_argument naming "frames" if a frame is outside the edited range or none is
/// given, and as RenderStickFigures.
std::string AnimationSvg(const Motion& source, const AnimationResult& result,
                         const std::vector<int>& frames,
                         const Eigen::Vector3d& up = Eigen::Vector3d::UnitY(),
                         const std::string& title = "");

}  // namespace ikopt
