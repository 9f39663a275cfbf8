// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "collision/link_distance.h"

#include <limits>

namespace ikopt {

std::vector<Eigen::Isometry3d> ShapePoses(const CollisionModel& model, int link,
                                          const Kinematics& kin) {
  const LinkGeometry& g = model.link(link);
  const Eigen::Isometry3d X_WL = kin.FramePose(g.frame);
  std::vector<Eigen::Isometry3d> poses;
  poses.reserve(g.shapes.size());
  for (const auto& s : g.shapes) poses.push_back(X_WL * s.X_LS);
  return poses;
}

DistanceResult LinkDistance(const CollisionModel& model, int a, int b, const Kinematics& kin) {
  const auto Xa = ShapePoses(model, a, kin);
  const auto Xb = ShapePoses(model, b, kin);
  DistanceResult best;
  best.distance = std::numeric_limits<double>::infinity();
  const auto& sa = model.link(a).shapes;
  const auto& sb = model.link(b).shapes;
  for (size_t i = 0; i < sa.size(); ++i) {
    for (size_t j = 0; j < sb.size(); ++j) {
      const DistanceResult r = SignedDistance(sa[i].shape, Xa[i], sb[j].shape, Xb[j]);
      if (r.distance < best.distance) best = r;
    }
  }
  return best;
}

DistanceResult LinkShapeDistance(const CollisionModel& model, int a, const Kinematics& kin,
                                 const Shape& b, const Eigen::Isometry3d& X_WB) {
  const auto Xa = ShapePoses(model, a, kin);
  DistanceResult best;
  best.distance = std::numeric_limits<double>::infinity();
  const auto& sa = model.link(a).shapes;
  for (size_t i = 0; i < sa.size(); ++i) {
    const DistanceResult r = SignedDistance(sa[i].shape, Xa[i], b, X_WB);
    if (r.distance < best.distance) best = r;
  }
  return best;
}

}  // namespace ikopt
