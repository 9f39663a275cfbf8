// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "collision/allowed_pairs.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>

#include "collision/link_distance.h"
#include "skeleton/kinematics.h"

namespace ikopt {

const char* DisableReasonName(DisableReason reason) {
  switch (reason) {
    case DisableReason::kAdjacent: return "adjacent";
    case DisableReason::kRigid: return "rigid";
    case DisableReason::kDefault: return "default";
    case DisableReason::kNever: return "never";
    case DisableReason::kAlways: return "always";
    case DisableReason::kSrdf: return "srdf";
    case DisableReason::kUser: return "user";
  }
  return "unknown";
}

void AllowedCollisionMatrix::Disable(int a, int b, DisableReason reason) {
  if (a < 0 || b < 0 || a >= num_links_ || b >= num_links_ || a == b) {
    throw std::invalid_argument("allowed collision matrix: bad link pair (" + std::to_string(a) +
                                ", " + std::to_string(b) + ")");
  }
  if (IsDisabled(a, b)) return;
  disabled_.push_back({std::min(a, b), std::max(a, b), reason});
}

std::optional<DisableReason> AllowedCollisionMatrix::Reason(int a, int b) const {
  const int lo = std::min(a, b), hi = std::max(a, b);
  for (const auto& d : disabled_) {
    if (d.a == lo && d.b == hi) return d.reason;
  }
  return std::nullopt;
}

std::vector<std::pair<int, int>> AllowedCollisionMatrix::CheckedPairs() const {
  std::vector<std::pair<int, int>> pairs;
  for (int a = 0; a < num_links_; ++a) {
    for (int b = a + 1; b < num_links_; ++b) {
      if (!IsDisabled(a, b)) pairs.emplace_back(a, b);
    }
  }
  return pairs;
}

Eigen::VectorXd DefaultConfiguration(const Skeleton& skeleton) {
  Eigen::VectorXd q(skeleton.num_dofs());
  for (int i = 0; i < q.size(); ++i) {
    const double lo = skeleton.lower_limits()[i], hi = skeleton.upper_limits()[i];
    if (lo <= 0.0 && 0.0 <= hi) {
      q[i] = 0.0;
    } else if (std::isfinite(lo) && std::isfinite(hi)) {
      q[i] = 0.5 * (lo + hi);
    } else {
      q[i] = std::isfinite(lo) ? lo : hi;
    }
  }
  return q;
}

std::vector<ClosePair> DisableClosePairs(const Skeleton& skeleton, const CollisionModel& model,
                                         const std::vector<Eigen::VectorXd>& poses,
                                         double clearance, DisableReason reason,
                                         AllowedCollisionMatrix* acm) {
  std::vector<ClosePair> disabled;
  Kinematics kin(skeleton);
  for (size_t i = 0; i < poses.size(); ++i) {
    kin.Update(poses[i]);
    for (const auto& [a, b] : acm->CheckedPairs()) {
      DistanceResult d;
      if (!LinkDistanceBelow(model, a, b, kin, clearance, &d)) continue;
      acm->Disable(a, b, reason);
      disabled.push_back({a, b, d.distance, static_cast<int>(i)});
    }
  }
  return disabled;
}

AllowedCollisionMatrix ComputeAllowedCollisions(const Skeleton& skeleton,
                                                const CollisionModel& model,
                                                const AllowedPairOptions& options) {
  const int n = model.num_links();
  AllowedCollisionMatrix acm(n);
  // Rigid bodies: union-find over fixed joints (frame ids of links).
  std::vector<int> parent(skeleton.num_frames());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (int j = 0; j < skeleton.num_joints(); ++j) {
    const JointInfo& J = skeleton.joint(JointId{j});
    if (J.type == JointType::kFixed) {
      parent[find(J.parent_frame.value)] = find(J.child_frame.value);
    }
  }
  auto body = [&](int link) { return find(model.link(link).frame.value); };
  if (options.rigid) {
    for (int a = 0; a < n; ++a) {
      for (int b = a + 1; b < n; ++b) {
        if (body(a) == body(b)) acm.Disable(a, b, DisableReason::kRigid);
      }
    }
  }
  if (options.adjacent) {
    for (int j = 0; j < skeleton.num_joints(); ++j) {
      const JointInfo& J = skeleton.joint(JointId{j});
      if (J.type == JointType::kFixed) continue;
      const int bp = find(J.parent_frame.value), bc = find(J.child_frame.value);
      for (int a = 0; a < n; ++a) {
        for (int b = 0; b < n; ++b) {
          if (a != b && body(a) == bp && body(b) == bc) acm.Disable(a, b, DisableReason::kAdjacent);
        }
      }
    }
  }
  if (options.default_pose && n > 1) {
    DisableClosePairs(skeleton, model, {DefaultConfiguration(skeleton)}, 0.0,
                      DisableReason::kDefault, &acm);
  }
  if (options.samples > 0) {
    const auto pairs = acm.CheckedPairs();
    std::vector<int> hits(pairs.size(), 0);
    std::mt19937_64 rng(options.seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    Kinematics kin(skeleton);
    Eigen::VectorXd q(skeleton.num_dofs());
    for (int s = 0; s < options.samples; ++s) {
      for (int i = 0; i < q.size(); ++i) {
        double lo = skeleton.lower_limits()[i], hi = skeleton.upper_limits()[i];
        const double span = skeleton.dof_is_translation(i) ? 1.0 : M_PI;
        if (!std::isfinite(lo)) lo = -span;
        if (!std::isfinite(hi)) hi = span;
        q[i] = lo + (hi - lo) * unit(rng);
      }
      kin.Update(q);
      for (size_t p = 0; p < pairs.size(); ++p) {
        if (LinkDistance(model, pairs[p].first, pairs[p].second, kin).distance < 0.0) ++hits[p];
      }
    }
    for (size_t p = 0; p < pairs.size(); ++p) {
      if (hits[p] == 0) acm.Disable(pairs[p].first, pairs[p].second, DisableReason::kNever);
      if (hits[p] == options.samples) {
        acm.Disable(pairs[p].first, pairs[p].second, DisableReason::kAlways);
      }
    }
  }
  return acm;
}

}  // namespace ikopt
