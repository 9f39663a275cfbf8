// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// RetargetSvg: the `ikopt retarget --svg` strip. For each chosen frame a column with the source
// figure (grey, dashed: the clip's bones mapped into the robot's world by the retarget's scale
// and rotation, RetargetResult::ToRobotWorld) beside the robot (blue: its stick figure from the
// URDF's joint frames, render/stick_figure.h), the source shifted sideways by `gap` metres so the
// two stand side by side in the front view (and overlap in the side view, where their poses
// compare directly); locked contact points as red dots. Robot world: z up, x forward.
//
// Thread-safety: reentrant.
#pragma once

#include <string>
#include <vector>

#include "character/motion.h"
#include "character/retarget.h"

namespace ikopt {

/// `count` frames evenly spread over the retargeted range (first and last included).
std::vector<int> DefaultRetargetSvgFrames(const RetargetResult& result, int count = 6);

/// The SVG strip of `frames` (clip frame numbers inside the retargeted range). Throws
/// std::invalid_argument naming "frames" if a frame is outside the range or none is given.
std::string RetargetSvg(const Motion& source, const RetargetResult& result,
                        const std::vector<int>& frames, const std::string& title = "",
                        double gap = 0.8);

}  // namespace ikopt
