// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "character/bone_capsules.h"

#include <Eigen/Geometry>
#include <cmath>
#include <set>
#include <stdexcept>

namespace ikopt {
namespace {

void CheckBone(const Motion& clip, const std::string& name, const std::string& field) {
  if (!clip.FindJoint(name)) {
    throw std::invalid_argument(field + ": '" + name + "' is not a joint of the BVH");
  }
}

}  // namespace

BoneCapsules MakeBoneCapsules(const Motion& clip, const FigureSkeleton& figure,
                              const BoneCapsuleOptions& options, const std::string& end_suffix) {
  if (!figure.skeleton) throw std::invalid_argument("figure.skeleton: null");
  if (!(std::isfinite(options.default_radius_fraction) && options.default_radius_fraction > 0)) {
    throw std::invalid_argument("default_radius_fraction: must be finite and > 0");
  }
  if (!(std::isfinite(options.min_radius_m) && options.min_radius_m > 0)) {
    throw std::invalid_argument("min_radius_m: must be finite and > 0");
  }
  for (const auto& [bone, r] : options.radius_m) {
    CheckBone(clip, bone, "radius_m");
    if (!(std::isfinite(r) && r >= 0.0)) {
      throw std::invalid_argument("radius_m." + bone + ": must be a number >= 0 (m)");
    }
  }
  std::set<std::string> only;
  for (const std::string& b : options.bones) {
    CheckBone(clip, b, "bones");
    only.insert(b);
  }
  const Skeleton& sk = *figure.skeleton;
  // Children of each joint, in clip order (pre-order: a child follows its parent).
  std::vector<std::vector<int>> children(clip.num_joints());
  for (int j = 0; j < clip.num_joints(); ++j) {
    if (clip.joints[j].parent >= 0) children.at(clip.joints[j].parent).push_back(j);
  }
  auto model = std::make_shared<CollisionModel>();
  BoneCapsules out;
  for (int j = 0; j < clip.num_joints(); ++j) {
    const MotionJoint& joint = clip.joints[j];
    if (!only.empty() && only.count(joint.name) == 0) continue;
    const std::optional<FrameId> frame = sk.FindFrame(joint.name);
    if (!frame) {
      throw std::invalid_argument("figure: no link '" + joint.name +
                                  "' (a skeleton made from another clip)");
    }
    const auto given = options.radius_m.find(joint.name);
    if (given != options.radius_m.end() && given->second == 0.0) continue;  // no capsule
    std::vector<std::pair<std::string, Eigen::Vector3d>> ends;
    for (int c : children[j]) ends.push_back({clip.joints[c].name, clip.joints[c].offset_m});
    if (joint.end_m) ends.push_back({joint.name + end_suffix, *joint.end_m});
    for (const auto& [child, p_J1] : ends) {
      const double length = p_J1.norm();
      if (!(length > 0.0)) continue;  // a child at the joint's own origin: no bone
      BoneCapsule cap;
      cap.bone = joint.name;
      cap.child = child;
      cap.p_J1 = p_J1;
      cap.length = length;
      cap.radius_given = given != options.radius_m.end();
      cap.radius = cap.radius_given
                       ? given->second
                       : std::max(options.min_radius_m, options.default_radius_fraction * length);
      PlacedShape placed;
      placed.shape = Shape::Capsule(cap.radius, length);
      placed.X_LS.translation() = 0.5 * p_J1;
      placed.X_LS.linear() =
          Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), p_J1 / length)
              .toRotationMatrix();
      placed.source = "bone " + joint.name + " -> " + child;
      model->AddShape(joint.name, *frame, std::move(placed));
      out.capsules.push_back(std::move(cap));
    }
  }
  out.model = std::move(model);
  return out;
}

AllowedCollisionMatrix BoneCapsuleAllowedPairs(const Skeleton& skeleton,
                                               const CollisionModel& model,
                                               const std::vector<Eigen::VectorXd>& q_references,
                                               double clearance,
                                               std::vector<TouchingPair>* touching) {
  for (size_t i = 0; i < q_references.size(); ++i) {
    if (q_references[i].size() != skeleton.num_dofs() || !q_references[i].allFinite()) {
      throw std::invalid_argument("q_references[" + std::to_string(i) + "]: expected " +
                                  std::to_string(skeleton.num_dofs()) + " finite values");
    }
  }
  if (!std::isfinite(clearance)) throw std::invalid_argument("clearance: must be finite");
  // Topology only: the reference poses below take the place of the default-pose rule (a BVH
  // figure's all-zero pose need not be one the clip ever shows).
  AllowedPairOptions topology;
  topology.default_pose = false;
  AllowedCollisionMatrix acm = ComputeAllowedCollisions(skeleton, model, topology);
  const std::vector<ClosePair> close =
      DisableClosePairs(skeleton, model, q_references, clearance, DisableReason::kUser, &acm);
  if (touching) {
    for (const ClosePair& c : close) {
      touching->push_back({model.link(c.a).link, model.link(c.b).link, c.distance, c.pose});
    }
  }
  return acm;
}

}  // namespace ikopt
