// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "collision/link_distance.h"

#include <algorithm>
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

bool LinkDistanceBelow(const CollisionModel& model, int a, int b, const Kinematics& kin,
                       double cutoff, DistanceResult* out) {
  const LinkGeometry& ga = model.link(a);
  const LinkGeometry& gb = model.link(b);
  const Eigen::Isometry3d X_WLa = kin.FramePose(ga.frame);
  const Eigen::Isometry3d X_WLb = kin.FramePose(gb.frame);
  // With one shape on each side the link spheres are the shape spheres: the caller's broad
  // phase has already looked at them.
  const bool cull = ga.shapes.size() > 1 || gb.shapes.size() > 1;
  bool found = false;
  double best = std::numeric_limits<double>::infinity();
  // *out is written whenever a pair improves; on a false return it may hold such a pair, which
  // the header allows callers to ignore (they only see 'proven ≥ cutoff').
  for (const PlacedShape& sa : ga.shapes) {
    const Eigen::Isometry3d X_WSa = X_WLa * sa.X_LS;
    const Eigen::Vector3d c_a = X_WLa * sa.p_LC;
    for (const PlacedShape& sb : gb.shapes) {
      const double bound = std::min(cutoff, best);
      if (cull && (X_WLb * sb.p_LC - c_a).norm() - sa.bounding_radius - sb.bounding_radius >=
                      bound) {
        continue;
      }
      DistanceResult r;
      if (!SignedDistanceBelow(sa.shape, X_WSa, sb.shape, X_WLb * sb.X_LS, bound, &r)) continue;
      if (r.distance < best || !found) {
        best = r.distance;
        *out = r;
        found = true;
      }
    }
  }
  if (found && best >= cutoff) {
    // Only distances ≥ cutoff were computed (some pairs skipped may be closer, but ≥ cutoff too).
    return false;
  }
  return found;
}

DistanceResult LinkDistance(const CollisionModel& model, int a, int b, const Kinematics& kin) {
  DistanceResult best;
  best.distance = std::numeric_limits<double>::infinity();
  LinkDistanceBelow(model, a, b, kin, std::numeric_limits<double>::infinity(), &best);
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
