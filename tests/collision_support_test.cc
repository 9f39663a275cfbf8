// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// The fast paths of the distance query against their plain versions, on the shared models:
// hill-climbing hull support (cold start from the 14-vertex table, warm start from any vertex)
// against a linear scan over the vertices, and the early-stopping queries (SignedDistanceBelow,
// LinkDistanceBelow) against the full ones.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "collision/distance.h"
#include "collision/link_distance.h"
#include "io/collision_loader.h"
#include "support/test_support.h"

namespace ikopt {
namespace {

using testing::LoadModel;
using testing::ModelPath;

CollisionSetup LoadSetup(const std::string& model, const Skeleton& sk) {
  CollisionLoadOptions o;
  o.pairs.samples = 0;  // every non-adjacent pair
  o.pairs.default_pose = false;
  auto s = LoadUrdfCollision(ModelPath(model), sk, o);
  if (!s.ok()) throw std::runtime_error(s.error());
  return std::move(s).value();
}

Eigen::Vector3d RandomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Vector3d d;
  do {
    d = Eigen::Vector3d(g(rng), g(rng), g(rng));
  } while (d.norm() < 1e-6);
  return d.normalized();
}

TEST(HullSupport, HillClimbingEqualsTheLinearScanOnEverySharedHull) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf", "panda/meshes/collision/link0.stl",
                            "iiwa14/iiwa14_primitive_collision.urdf");
  int hulls = 0;
  for (const char* model : {"panda/panda.urdf", "iiwa14/iiwa14_primitive_collision.urdf"}) {
    const Skeleton sk = LoadModel(model);
    const CollisionSetup setup = LoadSetup(model, sk);
    std::mt19937_64 rng(11);
    for (const LinkGeometry& g : setup.model->links()) {
      for (const PlacedShape& ps : g.shapes) {
        if (ps.shape.type() != ShapeType::kConvex) continue;
        ++hulls;
        const auto& V = ps.shape.hull()->vertices;
        std::uniform_int_distribution<int> any(0, static_cast<int>(V.size()) - 1);
        int chained = -1;  // warm start from the previous direction's answer, as GJK does
        Eigen::Vector3d d = RandomUnit(rng);
        for (int k = 0; k < 2000; ++k) {
          // Alternate far jumps and small turns of the direction.
          d = k % 2 ? RandomUnit(rng) : Eigen::Vector3d((d + 0.05 * RandomUnit(rng)).normalized());
          double scan = -std::numeric_limits<double>::infinity();
          for (const auto& v : V) scan = std::max(scan, d.dot(v));
          const std::string where = g.link + " " + ps.source + " k=" + std::to_string(k);
          EXPECT_NEAR(d.dot(ps.shape.CoreSupport(d)), scan, 1e-12) << where;
          const Eigen::Vector3d warm = ps.shape.CoreSupport(d, &chained);
          EXPECT_NEAR(d.dot(warm), scan, 1e-12) << where;
          ASSERT_GE(chained, 0);
          ASSERT_LT(chained, static_cast<int>(V.size()));
          EXPECT_EQ(warm, V[chained]) << where;  // the hint names the returned vertex
          int random_start = any(rng);
          EXPECT_NEAR(d.dot(ps.shape.CoreSupport(d, &random_start)), scan, 1e-12) << where;
        }
      }
    }
  }
  EXPECT_EQ(hulls, 9 + 2);  // Panda link0..7 + hand; iiwa14 link 7 and the end effector
}

// Every checked pair of three models at random configurations, several cutoffs.
TEST(DistanceBelow, EqualsTheFullQueryOrProvesTheCutoff) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf", "panda/meshes/collision/link0.stl",
                            "iiwa14/iiwa14_primitive_collision.urdf",
                            "iiwa14/iiwa14_spheres_collision.urdf");
  const double kInf = std::numeric_limits<double>::infinity();
  int stopped = 0, computed = 0, shape_stopped = 0;
  for (const char* model : {"panda/panda.urdf", "iiwa14/iiwa14_primitive_collision.urdf",
                            "iiwa14/iiwa14_spheres_collision.urdf"}) {
    const Skeleton sk = LoadModel(model);
    const CollisionSetup setup = LoadSetup(model, sk);
    const CollisionModel& m = *setup.model;
    std::mt19937_64 rng(5);
    Kinematics kin(sk);
    for (int trial = 0; trial < 40; ++trial) {
      kin.Update(testing::RandomConfiguration(sk, rng));
      for (const auto& [a, b] : setup.allowed.CheckedPairs()) {
        const DistanceResult full = LinkDistance(m, a, b, kin);
        for (double cutoff : {-0.01, 0.0, 0.015, 0.05, 0.2, kInf}) {
          DistanceResult below;
          const std::string where = std::string(model) + " " + m.link(a).link + " / " +
                                    m.link(b).link + " cutoff " + std::to_string(cutoff);
          if (LinkDistanceBelow(m, a, b, kin, cutoff, &below)) {
            ++computed;
            EXPECT_LT(below.distance, cutoff) << where;
            EXPECT_EQ(below.distance, full.distance) << where;  // bit for bit: same pair
            EXPECT_EQ(below.p_WA, full.p_WA) << where;
            EXPECT_EQ(below.p_WB, full.p_WB) << where;
            EXPECT_EQ(below.n_W, full.n_W) << where;
          } else {
            ++stopped;
            EXPECT_GE(full.distance, cutoff - 1e-12) << where;
          }
        }
        // The shape-level query on the first shapes: false only when proven.
        const PlacedShape& sa = m.link(a).shapes[0];
        const PlacedShape& sb = m.link(b).shapes[0];
        const Eigen::Isometry3d X_WA = kin.FramePose(m.link(a).frame) * sa.X_LS;
        const Eigen::Isometry3d X_WB = kin.FramePose(m.link(b).frame) * sb.X_LS;
        const DistanceResult exact = SignedDistance(sa.shape, X_WA, sb.shape, X_WB);
        for (double cutoff : {0.0, 0.015, 0.05}) {
          DistanceResult r;
          if (SignedDistanceBelow(sa.shape, X_WA, sb.shape, X_WB, cutoff, &r)) {
            EXPECT_EQ(r.distance, exact.distance);
            EXPECT_EQ(r.p_WA, exact.p_WA);
          } else {
            ++shape_stopped;
            EXPECT_GE(exact.distance, cutoff - 1e-12);
          }
        }
      }
    }
  }
  // Both outcomes happen (the test would not notice a query that never stops early).
  EXPECT_GT(stopped, 0);
  EXPECT_GT(computed, 0);
  EXPECT_GT(shape_stopped, 0);
}

}  // namespace
}  // namespace ikopt
