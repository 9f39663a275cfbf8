// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "character/figure_limits.h"

#include <stdexcept>

namespace ikopt {

void ApplyFigureLimits(const FigureLimits& limits, const FigureSkeleton& figure,
                       JointBounds* bounds) {
  if (bounds == nullptr) throw std::invalid_argument("bounds: null");
  if (!figure.skeleton) throw std::invalid_argument("figure.skeleton: null");
  for (const ChannelLimit& l : limits.limits) {
    const std::string dof = l.joint + "_" + MotionChannelName(l.channel);
    bounds->Set(*figure.skeleton, dof, l.lower, l.upper);
  }
}

}  // namespace ikopt
