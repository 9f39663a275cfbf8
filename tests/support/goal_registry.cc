// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "tests/support/goal_registry.h"

#include <algorithm>
#include <limits>
#include <cmath>
#include <memory>

#include "objectives/aim_goal.h"
#include "objectives/banded_goal.h"
#include "collision/link_distance.h"
#include "objectives/collision_goal.h"
#include "objectives/direction_goal.h"
#include "objectives/distance_goal.h"
#include "objectives/half_space_goal.h"
#include "objectives/joint_limit_avoidance_goal.h"
#include "objectives/line_goal.h"
#include "objectives/orientation_goal.h"
#include "objectives/plane_goal.h"
#include "objectives/pose_goal.h"
#include "objectives/position_goal.h"
#include "objectives/posture_goal.h"
#include "objectives/smoothness_goal.h"
#include "objectives/support_polygon_goal.h"
#include "objectives/vector_pair_orientation_goal.h"

namespace ikopt::testing {
namespace {

// Draws from raw bits (std::uniform_real_distribution is implementation-defined).
double Uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * (static_cast<double>(rng() >> 11) * 0x1.0p-53);
}

int UniformInt(std::mt19937_64& rng, int n) { return static_cast<int>(rng() % n); }

Eigen::Vector3d RandomUnit(std::mt19937_64& rng) {
  for (;;) {
    const Eigen::Vector3d v(Uniform(rng, -1, 1), Uniform(rng, -1, 1), Uniform(rng, -1, 1));
    const double n = v.norm();
    if (n > 0.1 && n <= 1.0) return v / n;
  }
}

Eigen::Vector3d RandomPoint(std::mt19937_64& rng, double radius) {
  return Eigen::Vector3d(Uniform(rng, -radius, radius), Uniform(rng, -radius, radius),
                         Uniform(rng, -radius, radius));
}

Eigen::Matrix3d RandomRotation(std::mt19937_64& rng) {
  Eigen::Quaterniond q(Uniform(rng, -1, 1), Uniform(rng, -1, 1), Uniform(rng, -1, 1),
                       Uniform(rng, -1, 1));
  if (q.norm() < 1e-3) q = Eigen::Quaterniond::Identity();
  return q.normalized().toRotationMatrix();
}

// A frame that some DOF moves (leaf frames first: the usual end effectors).
FrameId PickFrame(const Skeleton& sk, std::mt19937_64& rng) {
  std::vector<FrameId> moving;
  for (FrameId f : sk.LeafFrames()) {
    if (!sk.SupportingDofs(f).empty()) moving.push_back(f);
  }
  if (moving.empty()) {
    for (int i = 0; i < sk.num_frames(); ++i) {
      if (!sk.SupportingDofs(FrameId{i}).empty()) moving.push_back(FrameId{i});
    }
  }
  if (moving.empty()) return sk.root_frame();
  return moving[UniformInt(rng, static_cast<int>(moving.size()))];
}

FrameId PickAnyFrame(const Skeleton& sk, std::mt19937_64& rng) {
  return FrameId{UniformInt(rng, sk.num_frames())};
}

ObjectivePtr MakePosition(const Skeleton& sk, const Kinematics& kin, std::mt19937_64& rng) {
  const FrameId f = PickFrame(sk, rng);
  const Eigen::Vector3d p_FQ = RandomPoint(rng, 0.1);
  return std::make_shared<PositionGoal>(sk, f, kin.PointPosition(f, p_FQ), p_FQ);
}

ObjectivePtr MakeOrientation(const Skeleton& sk, const Kinematics& kin, std::mt19937_64& rng) {
  const FrameId f = PickFrame(sk, rng);
  return std::make_shared<OrientationGoal>(sk, f, kin.FrameRotation(f));
}

ObjectivePtr MakePose(const Skeleton& sk, const Kinematics& kin, std::mt19937_64& rng) {
  const FrameId f = PickFrame(sk, rng);
  Eigen::Isometry3d X_FE = Eigen::Isometry3d::Identity();
  if (UniformInt(rng, 2) == 1) {
    X_FE.linear() = RandomRotation(rng);
    X_FE.translation() = RandomPoint(rng, 0.1);
  }
  return std::make_shared<PoseGoal>(sk, f, kin.FramePose(f) * X_FE, Uniform(rng, 0.2, 2.0), X_FE);
}

ObjectivePtr MakeVectorPair(const Skeleton& sk, const Kinematics& kin, std::mt19937_64& rng) {
  const FrameId f = PickFrame(sk, rng);
  return std::make_shared<VectorPairOrientationGoal>(sk, f, kin.FrameRotation(f));
}

ObjectivePtr MakeAim(const Skeleton& sk, const Kinematics& kin, std::mt19937_64& rng) {
  const FrameId f = PickFrame(sk, rng);
  const Eigen::Vector3d a_F = RandomUnit(rng) * Uniform(rng, 0.5, 2.0);  // any length
  const Eigen::Vector3d p_FQ = RandomPoint(rng, 0.05);
  const Eigen::Vector3d p_WQ = kin.PointPosition(f, p_FQ);
  const Eigen::Vector3d p_WT =
      p_WQ + kin.FrameRotation(f) * a_F.normalized() * Uniform(rng, 0.3, 1.5);
  return std::make_shared<AimGoal>(sk, f, a_F, p_WT, p_FQ);
}

ObjectivePtr MakeDirection(const Skeleton& sk, const Kinematics& kin, std::mt19937_64& rng) {
  const FrameId f = PickFrame(sk, rng);
  const Eigen::Vector3d a_F = RandomUnit(rng);
  return std::make_shared<DirectionGoal>(sk, f, a_F, kin.FrameRotation(f) * a_F * 3.0);
}

ObjectivePtr MakeLine(const Skeleton& sk, const Kinematics& kin, std::mt19937_64& rng) {
  const FrameId f = PickFrame(sk, rng);
  const Eigen::Vector3d p_FQ = RandomPoint(rng, 0.1);
  const Eigen::Vector3d d = RandomUnit(rng);
  const Eigen::Vector3d p_WO = kin.PointPosition(f, p_FQ) + Uniform(rng, -1, 1) * d;
  return std::make_shared<LineGoal>(sk, f, p_WO, d, p_FQ);
}

ObjectivePtr MakePlane(const Skeleton& sk, const Kinematics& kin, std::mt19937_64& rng) {
  const FrameId f = PickFrame(sk, rng);
  const Eigen::Vector3d p_FQ = RandomPoint(rng, 0.1);
  const Eigen::Vector3d n = RandomUnit(rng);
  return std::make_shared<PlaneGoal>(sk, f, 2.0 * n, n.dot(kin.PointPosition(f, p_FQ)), p_FQ);
}

ObjectivePtr MakeHalfSpace(const Skeleton& sk, const Kinematics& kin, std::mt19937_64& rng) {
  const FrameId f = PickFrame(sk, rng);
  const Eigen::Vector3d p_FQ = RandomPoint(rng, 0.1);
  const Eigen::Vector3d n = RandomUnit(rng);
  // On the boundary or inside by up to 5 cm.
  const double inside = UniformInt(rng, 2) == 0 ? 0.0 : Uniform(rng, 0.0, 0.05);
  return std::make_shared<HalfSpaceGoal>(sk, f, n, n.dot(kin.PointPosition(f, p_FQ)) + inside,
                                         p_FQ);
}

// Small spheres on up to three moving links (self pairs between them, unless they overlap at
// the attained configuration) and a half-space obstacle below them; margin and band chosen so
// every distance is beyond margin + band there (r = 0), while random configurations often
// push a sphere into the half space (the goal is active).
ObjectivePtr MakeCollision(const Skeleton& sk, const Kinematics& kin, std::mt19937_64& rng) {
  std::vector<FrameId> links;
  for (int i = 0; i < sk.num_frames(); ++i) {
    const FrameId f{i};
    if (sk.frame(f).is_link && !sk.SupportingDofs(f).empty()) links.push_back(f);
  }
  if (links.empty()) links.push_back(sk.root_frame());
  auto model = std::make_shared<CollisionModel>();
  const int count = std::min<int>(3, static_cast<int>(links.size()));
  for (int k = 0; k < count; ++k) {
    const FrameId f = links[UniformInt(rng, static_cast<int>(links.size()))];
    if (model->Find(sk.frame(f).name)) continue;
    PlacedShape s;
    s.shape = Shape::Sphere(Uniform(rng, 0.01, 0.03));
    s.X_LS.translation() = RandomPoint(rng, 0.05);
    model->AddShape(sk.frame(f).name, f, s);
  }
  // Self pairs only if no two spheres are within 2 cm at the attained configuration.
  AllowedCollisionMatrix allowed(model->num_links());
  double min_self = std::numeric_limits<double>::infinity();
  for (const auto& [a, b] : allowed.CheckedPairs()) {
    min_self = std::min(min_self, LinkDistance(*model, a, b, kin).distance);
  }
  CollisionGoalOptions o;
  o.self = min_self > 0.02;
  o.margin = o.self ? std::min(0.05, 0.4 * min_self) : 0.02;
  o.smoothing = o.self ? std::min(0.02, 0.3 * min_self) : 0.01;
  const Eigen::Vector3d n = RandomUnit(rng);
  double lowest = std::numeric_limits<double>::infinity();
  for (int i = 0; i < model->num_links(); ++i) {
    const LinkGeometry& g = model->link(i);
    lowest = std::min(lowest, n.dot(kin.PointPosition(g.frame, g.shapes[0].X_LS.translation())) -
                                  g.shapes[0].shape.radius());
  }
  CollisionObstacle floor;
  floor.name = "floor";
  floor.shape = Shape::HalfSpace();
  floor.X_PS.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), n).matrix();
  floor.X_PS.translation() = (lowest - o.margin - o.smoothing - Uniform(rng, 1e-3, 0.02)) * n;
  o.obstacles.push_back(floor);
  return std::make_shared<CollisionGoal>(sk, model, allowed, o);
}

ObjectivePtr MakeDistance(const Skeleton& sk, const Kinematics& kin, std::mt19937_64& rng) {
  const FrameId a = PickFrame(sk, rng);
  FrameId b = PickAnyFrame(sk, rng);
  const Eigen::Vector3d p_AQ = RandomPoint(rng, 0.1), p_BQ = RandomPoint(rng, 0.1);
  const double rho = (kin.PointPosition(a, p_AQ) - kin.PointPosition(b, p_BQ)).norm();
  switch (UniformInt(rng, 3)) {
    case 0:  // exact distance
      return std::make_shared<DistanceGoal>(sk, a, p_AQ, b, p_BQ, rho, rho);
    case 1:  // a range around the current distance
      return std::make_shared<DistanceGoal>(sk, a, p_AQ, b, p_BQ,
                                            std::max(0.0, rho - Uniform(rng, 0.0, 0.05)),
                                            rho + Uniform(rng, 0.0, 0.05));
    default:  // at least some distance apart
      return std::make_shared<DistanceGoal>(sk, a, p_AQ, b, p_BQ, rho * Uniform(rng, 0.5, 1.0));
  }
}

ObjectivePtr MakeBanded(const Skeleton& sk, const Kinematics& kin, std::mt19937_64& rng) {
  ObjectivePtr inner;
  switch (UniformInt(rng, 3)) {
    case 0:
      inner = MakePosition(sk, kin, rng);
      break;
    case 1:
      inner = MakeOrientation(sk, kin, rng);
      break;
    default:
      inner = MakePose(sk, kin, rng);
      break;
  }
  const int m = inner->num_residuals();
  Eigen::VectorXd lo(m), hi(m);
  for (int i = 0; i < m; ++i) {
    lo[i] = -Uniform(rng, 0.0, 0.1);
    hi[i] = UniformInt(rng, 4) == 0 ? 0.0 : Uniform(rng, 0.0, 0.1);
  }
  return std::make_shared<BandedGoal>(inner, lo, hi);
}

ObjectivePtr MakeSupportPolygon(const Skeleton& sk, const Kinematics& kin, std::mt19937_64& rng) {
  // Root: the whole tree or a link whose subtree has mass.
  std::optional<FrameId> root;
  if (UniformInt(rng, 2) == 1) {
    std::vector<FrameId> links;
    for (int i = 0; i < sk.num_frames(); ++i) {
      const FrameId f{i};
      if (sk.frame(f).is_link && sk.SubtreeMass(f) > 0.0) links.push_back(f);
    }
    root = links[UniformInt(rng, static_cast<int>(links.size()))];
  }
  const Eigen::Vector3d up = UniformInt(rng, 2) == 0 ? Eigen::Vector3d::UnitZ() : RandomUnit(rng);
  const Eigen::Vector3d c = root ? kin.CenterOfMass(*root) : kin.CenterOfMass();
  // A regular K-gon of radius 2–10 cm whose interior contains c's projection.
  const Eigen::Vector3d helper =
      std::abs(up.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d e1 = (helper - helper.dot(up) * up).normalized(), e2 = up.cross(e1);
  const int K = 3 + UniformInt(rng, 4);
  const double radius = Uniform(rng, 0.02, 0.1), phase = Uniform(rng, 0, 2 * M_PI);
  const double ground = up.dot(c) - Uniform(rng, 0.0, 1.0);
  const double inscribed = radius * std::cos(M_PI / K);
  const Eigen::Vector3d centre =
      c - up.dot(c) * up + ground * up + Uniform(rng, 0.0, 0.9 * inscribed) * e1;
  std::vector<Eigen::Vector3d> polygon;
  const bool clockwise = UniformInt(rng, 2) == 1;
  for (int k = 0; k < K; ++k) {
    const double t = phase + (clockwise ? -1.0 : 1.0) * 2.0 * M_PI * k / K;
    polygon.push_back(centre + radius * (std::cos(t) * e1 + std::sin(t) * e2));
  }
  std::optional<double> height;
  if (UniformInt(rng, 2) == 1) height = up.dot(c) - ground;
  return std::make_shared<SupportPolygonGoal>(sk, polygon, root, up, height);
}

Eigen::VectorXd RandomStiffness(const Skeleton& sk, std::mt19937_64& rng) {
  Eigen::VectorXd k(sk.num_dofs());
  for (int i = 0; i < k.size(); ++i) k[i] = UniformInt(rng, 4) == 0 ? 0.0 : Uniform(rng, 0.1, 2.0);
  k[UniformInt(rng, static_cast<int>(k.size()))] = 1.0;  // at least one DOF
  return k;
}

ObjectivePtr MakePosture(const Skeleton& sk, const Kinematics& kin, std::mt19937_64& rng) {
  return std::make_shared<PostureGoal>(sk, kin.q(), RandomStiffness(sk, rng));
}

ObjectivePtr MakeSmoothness(const Skeleton& sk, const Kinematics& kin, std::mt19937_64& rng) {
  return std::make_shared<SmoothnessGoal>(sk, kin.q(), RandomStiffness(sk, rng));
}

ObjectivePtr MakeJointLimitAvoidance(const Skeleton& sk, const Kinematics& kin,
                                     std::mt19937_64& rng) {
  // Limits around θ* with θ* inside the middle band (so r(θ*) = 0), and narrow enough that
  // random configurations fall into the margin zones or beyond.
  const int n = sk.num_dofs();
  Eigen::VectorXd lo(n), hi(n);
  double f = 0.5;
  for (int i = 0; i < n; ++i) {
    const double a = Uniform(rng, 0.2, 1.0), b = Uniform(rng, 0.2, 1.0);
    lo[i] = kin.q()[i] - a;
    hi[i] = kin.q()[i] + b;
    f = std::min(f, std::min(a, b) / (a + b));
  }
  return std::make_shared<JointLimitAvoidanceGoal>(sk, lo, hi, 0.9 * f, Uniform(rng, 0.5, 2.0));
}

}  // namespace

std::vector<GoalFactory> AllGoalFactories() {
  std::vector<GoalFactory> all = {
      {"aim", MakeAim},
      {"banded", MakeBanded},
      {"direction", MakeDirection},
      {"collision", MakeCollision},
      {"distance", MakeDistance},
      {"half_space", MakeHalfSpace},
      {"joint_limit_avoidance", MakeJointLimitAvoidance},
      {"line", MakeLine},
      {"orientation", MakeOrientation},
      {"plane", MakePlane},
      {"pose", MakePose},
      {"position", MakePosition},
      {"posture", MakePosture},
      {"smoothness", MakeSmoothness},
      {"support_polygon", MakeSupportPolygon},
      {"vector_pair_orientation", MakeVectorPair},
  };
  std::sort(all.begin(), all.end(),
            [](const GoalFactory& a, const GoalFactory& b) { return a.type < b.type; });
  return all;
}

Eigen::VectorXd RandomGoalConfiguration(const Skeleton& sk, std::mt19937_64& rng) {
  Eigen::VectorXd q(sk.num_dofs());
  for (int i = 0; i < q.size(); ++i) {
    const double span = sk.dof_is_translation(i) ? 1.0 : M_PI;
    double lo = sk.lower_limits()[i], hi = sk.upper_limits()[i];
    if (!std::isfinite(lo)) lo = -span;
    if (!std::isfinite(hi)) hi = span;
    q[i] = Uniform(rng, lo, hi);
  }
  return q;
}

}  // namespace ikopt::testing
