// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "objectives/frame_goal.h"

#include "objectives/check.h"

namespace ikopt {

FrameGoal::FrameGoal(const Skeleton& skeleton, FrameId frame, const std::string& field)
    : frame_(frame) {
  CheckFrame(skeleton, frame, field);
}

}  // namespace ikopt
