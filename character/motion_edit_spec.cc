// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "character/motion_edit_spec.h"

namespace ikopt {

const char* AnimationGoalKindName(AnimationGoal::Kind kind) {
  switch (kind) {
    case AnimationGoal::Kind::kFootLock:
      return "foot_lock";
    case AnimationGoal::Kind::kPosition:
      return "position";
    case AnimationGoal::Kind::kAim:
      return "aim";
    case AnimationGoal::Kind::kDirection:
      return "direction";
    case AnimationGoal::Kind::kBalance:
      return "balance";
    case AnimationGoal::Kind::kPosture:
      return "posture";
    case AnimationGoal::Kind::kSmoothness:
      return "smoothness";
    case AnimationGoal::Kind::kCollision:
      return "collision";
  }
  return "unknown";
}

AnimationSpec::AnimationSpec() {
  solver_options.max_iterations = 25;
  solver_options.step_tolerance = 1e-9;
  solver_options.max_restarts = 0;
  solver_options.stall_steps = 0;
}

}  // namespace ikopt
