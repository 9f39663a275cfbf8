// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Signed distances of collision/distance.h against FCL 0.7 (an independent implementation) over
// random relative poses, and closed forms against the generic GJK/EPA path.
#include <gtest/gtest.h>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/distance.h>

#include <cstdio>
#include <memory>
#include <random>

#include "collision/distance.h"
#include "collision/mesh_hull.h"

namespace ikopt {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

std::shared_ptr<fcl::CollisionGeometryd> ToFcl(const Shape& s) {
  switch (s.type()) {
    case ShapeType::kSphere: return std::make_shared<fcl::Sphered>(s.radius());
    case ShapeType::kBox: return std::make_shared<fcl::Boxd>(2.0 * s.half_extents());
    case ShapeType::kCylinder:
      return std::make_shared<fcl::Cylinderd>(s.radius(), 2.0 * s.half_length());
    case ShapeType::kCapsule:
      return std::make_shared<fcl::Capsuled>(s.radius(), 2.0 * s.half_length());
    case ShapeType::kConvex: {
      auto v = std::make_shared<std::vector<Vector3d>>(s.hull()->vertices);
      auto f = std::make_shared<std::vector<int>>();
      for (const auto& t : s.hull()->faces) f->insert(f->end(), {3, t[0], t[1], t[2]});
      return std::make_shared<fcl::Convexd>(v, static_cast<int>(s.hull()->faces.size()), f);
    }
    case ShapeType::kHalfSpace: break;
  }
  return nullptr;
}

double FclDistance(const Shape& a, const Isometry3d& X_WA, const Shape& b, const Isometry3d& X_WB,
                   fcl::GJKSolverType solver = fcl::GST_LIBCCD) {
  fcl::CollisionObjectd oa(ToFcl(a), X_WA), ob(ToFcl(b), X_WB);
  fcl::DistanceRequestd request;
  request.enable_nearest_points = true;
  request.enable_signed_distance = true;
  request.gjk_solver_type = solver;
  request.distance_tolerance = 1e-12;
  fcl::DistanceResultd result;
  fcl::distance(&oa, &ob, request, result);
  return result.min_distance;
}

Isometry3d RandomPose(std::mt19937_64& rng, double spread) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Quaterniond q(u(rng), u(rng), u(rng), u(rng));
  if (q.norm() < 1e-3) q = Eigen::Quaterniond::Identity();
  Isometry3d X = Isometry3d::Identity();
  X.linear() = q.normalized().toRotationMatrix();
  X.translation() = spread * Vector3d(u(rng), u(rng), u(rng));
  return X;
}

// The witness invariant: p_B − p_A = d n, |n| = 1, witnesses on their shapes' boundaries.
void ExpectConsistent(const DistanceResult& r, double tol) {
  EXPECT_NEAR(r.n_W.norm(), 1.0, 1e-9);
  EXPECT_LE((r.p_WB - r.p_WA - r.distance * r.n_W).norm(), tol);
}

Shape RandomHull(std::mt19937_64& rng, double size) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Vector3d> pts;
  for (int i = 0; i < 40; ++i) {
    pts.push_back(size * Vector3d(u(rng), 0.6 * u(rng), 0.8 * u(rng)));
  }
  return ConvexHullOfPoints(pts, "random hull").value();
}

struct PairCase {
  const char* name;
  Shape a, b;
  double tol;  // vs FCL, separated poses
  // FCL's solver for the pair: GST_INDEP has the closed forms for spheres and capsules;
  // GST_LIBCCD's GJK is the accurate one on polytopes (GST_INDEP's is off by up to 2 cm on
  // some separated box–box poses, checked against a brute-force vertex/edge search).
  fcl::GJKSolverType solver = fcl::GST_INDEP;
};

// Separated poses (FCL's GJK-based pairs report 0 or a libccd estimate for penetration, so the
// cross-check over all poses uses only the pairs where FCL has closed forms; see below).
TEST(CollisionDistance, AgreesWithFclOnSeparatedPrimitives) {
  std::mt19937_64 rng(7);
  const std::vector<PairCase> cases = {
      {"sphere-sphere", Shape::Sphere(0.1), Shape::Sphere(0.2), 1e-9},
      {"sphere-capsule", Shape::Sphere(0.1), Shape::Capsule(0.05, 0.3), 1e-9},
      {"capsule-capsule", Shape::Capsule(0.08, 0.2), Shape::Capsule(0.05, 0.3), 1e-9},
      {"sphere-box", Shape::Sphere(0.1), Shape::Box(Vector3d(0.2, 0.3, 0.4)), 1e-9},
      {"box-box", Shape::Box(Vector3d(0.1, 0.2, 0.3)), Shape::Box(Vector3d(0.3, 0.1, 0.2)), 1e-9,
       fcl::GST_LIBCCD},
      {"box-capsule", Shape::Box(Vector3d(0.1, 0.2, 0.3)), Shape::Capsule(0.05, 0.3), 1e-9,
       fcl::GST_LIBCCD},
      // Cylinders: FCL's libccd GJK stops ~1e-8 m short on cylinder–cylinder and cylinder–sphere
      // (GST_INDEP, a closed form for sphere–cylinder, agrees with us to 1e-11 there).
      {"cylinder-box", Shape::Cylinder(0.1, 0.3), Shape::Box(Vector3d(0.3, 0.1, 0.2)), 1e-9,
       fcl::GST_LIBCCD},
      {"cylinder-sphere", Shape::Cylinder(0.1, 0.3), Shape::Sphere(0.1), 1e-9, fcl::GST_INDEP},
      {"cylinder-cylinder", Shape::Cylinder(0.1, 0.3), Shape::Cylinder(0.05, 0.2), 1e-9,
       fcl::GST_INDEP},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    int checked = 0;
    double worst = 0.0;
    for (int i = 0; i < 1000; ++i) {
      const Isometry3d Xa = RandomPose(rng, 0.6), Xb = RandomPose(rng, 0.6);
      const DistanceResult r = SignedDistance(c.a, Xa, c.b, Xb);
      ExpectConsistent(r, 1e-9);
      if (r.distance < 1e-3) continue;  // separated poses only here
      const double f = FclDistance(c.a, Xa, c.b, Xb, c.solver);
      worst = std::max(worst, std::abs(r.distance - f));
      ++checked;
    }
    EXPECT_GT(checked, 300) << c.name;
    EXPECT_LE(worst, c.tol) << c.name << " over " << checked << " poses";
    char text[64];
    std::snprintf(text, sizeof(text), "%.3g over %d poses", worst, checked);
    RecordProperty(std::string(c.name) + "_max_error_m", text);
  }
}

// Pairs where FCL 0.7's signed distance is a closed form (sphere–sphere, sphere–box): every
// pose, penetrating ones included. (Its libccd EPA asserts on some penetrating capsule poses, so
// capsules are checked against our own GJK/EPA path below instead.)
TEST(CollisionDistance, AgreesWithFclClosedFormsIncludingPenetration) {
  std::mt19937_64 rng(11);
  const std::vector<PairCase> cases = {
      {"sphere-sphere", Shape::Sphere(0.1), Shape::Sphere(0.2), 1e-9},
      {"sphere-box", Shape::Sphere(0.1), Shape::Box(Vector3d(0.2, 0.3, 0.4)), 1e-9},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    int penetrating = 0;
    double worst = 0.0;
    for (int i = 0; i < 1000; ++i) {
      const Isometry3d Xa = RandomPose(rng, 0.25), Xb = RandomPose(rng, 0.25);
      const DistanceResult r = SignedDistance(c.a, Xa, c.b, Xb);
      const double f = FclDistance(c.a, Xa, c.b, Xb, c.solver);
      worst = std::max(worst, std::abs(r.distance - f));
      penetrating += r.distance < 0.0;
    }
    EXPECT_GT(penetrating, 100) << c.name;
    EXPECT_LE(worst, c.tol) << c.name;
    char text[64];
    std::snprintf(text, sizeof(text), "%.3g over 1000 poses, %d penetrating", worst, penetrating);
    RecordProperty(std::string(c.name) + "_signed_max_error_m", text);
  }
}

// The generic GJK (separated) / EPA (overlapping) path against the closed forms, over every
// pose: two independent methods in this library.
TEST(CollisionDistance, GjkEpaAgreesWithClosedForms) {
  std::mt19937_64 rng(13);
  const std::vector<PairCase> cases = {
      {"sphere-sphere", Shape::Sphere(0.1), Shape::Sphere(0.2), 1e-9},
      {"sphere-capsule", Shape::Sphere(0.1), Shape::Capsule(0.05, 0.3), 1e-9},
      {"capsule-capsule", Shape::Capsule(0.08, 0.2), Shape::Capsule(0.05, 0.3), 1e-9},
      {"sphere-box", Shape::Sphere(0.1), Shape::Box(Vector3d(0.2, 0.3, 0.4)), 1e-9},
  };
  for (const auto& c : cases) {
    int penetrating = 0;
    double worst = 0.0, worst_n = 0.0;
    for (int i = 0; i < 1000; ++i) {
      const Isometry3d Xa = RandomPose(rng, 0.25), Xb = RandomPose(rng, 0.25);
      const DistanceResult r = SignedDistance(c.a, Xa, c.b, Xb);
      const DistanceResult g = SignedDistanceGjk(c.a, Xa, c.b, Xb);
      ExpectConsistent(g, 1e-9);
      worst = std::max(worst, std::abs(r.distance - g.distance));
      if (std::abs(r.distance) > 1e-3) worst_n = std::max(worst_n, (r.n_W - g.n_W).norm());
      penetrating += r.distance < 0.0;
    }
    EXPECT_GT(penetrating, 100) << c.name;
    EXPECT_LE(worst, c.tol) << c.name;
    EXPECT_LE(worst_n, 1e-6) << c.name;
    char text[80];
    std::snprintf(text, sizeof(text), "%.3g (normal %.3g) over 1000 poses, %d penetrating", worst,
                  worst_n, penetrating);
    RecordProperty(std::string(c.name) + "_gjk_vs_closed_form", text);
  }
}

// Convex hulls (qhull of random points) against FCL's Convex on separated poses.
TEST(CollisionDistance, HullsAgreeWithFclConvex) {
  std::mt19937_64 rng(17);
  const Shape a = RandomHull(rng, 0.15), b = RandomHull(rng, 0.1);
  const Shape box = Shape::Box(Vector3d(0.2, 0.1, 0.3));
  const Shape sphere = Shape::Sphere(0.07);
  for (const Shape* other : {&b, &box, &sphere}) {
    int checked = 0;
    double worst = 0.0;
    for (int i = 0; i < 1000; ++i) {
      const Isometry3d Xa = RandomPose(rng, 0.5), Xb = RandomPose(rng, 0.5);
      const DistanceResult r = SignedDistance(a, Xa, *other, Xb);
      ExpectConsistent(r, 1e-9);
      if (r.distance < 1e-3) continue;
      // libccd for polytopes; GST_INDEP for the sphere (libccd iterates on its surface).
      const fcl::GJKSolverType solver =
          other->type() == ShapeType::kSphere ? fcl::GST_INDEP : fcl::GST_LIBCCD;
      worst = std::max(worst, std::abs(r.distance - FclDistance(a, Xa, *other, Xb, solver)));
      ++checked;
    }
    EXPECT_GT(checked, 300);
    EXPECT_LE(worst, 1e-9) << other->Describe();
    char text[64];
    std::snprintf(text, sizeof(text), "%.3g over %d poses", worst, checked);
    RecordProperty("hull-" + other->Describe() + "_max_error_m", text);
  }
}

// Penetration on the GJK/EPA pairs (FCL cannot cross-check them: its libccd EPA asserts): the
// depth is the smallest translation that separates — moving B by (−d + ε) n leaves the shapes
// apart, by (−d − ε) n still overlapping (ε = 1 µm).
TEST(CollisionDistance, EpaDepthIsTheSeparatingTranslation) {
  std::mt19937_64 rng(19);
  const Shape hull_a = RandomHull(rng, 0.15), hull_b = RandomHull(rng, 0.1);
  const std::vector<PairCase> cases = {
      {"hull-hull", hull_a, hull_b, 1e-8},
      {"box-box", Shape::Box(Vector3d(0.1, 0.2, 0.3)), Shape::Box(Vector3d(0.3, 0.1, 0.2)), 1e-8},
      {"box-capsule", Shape::Box(Vector3d(0.1, 0.2, 0.3)), Shape::Capsule(0.05, 0.3), 1e-8},
      {"cylinder-box", Shape::Cylinder(0.1, 0.3), Shape::Box(Vector3d(0.3, 0.1, 0.2)), 1e-6},
      {"cylinder-cylinder", Shape::Cylinder(0.1, 0.3), Shape::Cylinder(0.05, 0.2), 1e-6},
      {"hull-sphere", hull_a, Shape::Sphere(0.07), 1e-8},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    int penetrating = 0;
    for (int i = 0; i < 1000; ++i) {
      const Isometry3d Xa = RandomPose(rng, 0.15), Xb = RandomPose(rng, 0.15);
      const DistanceResult r = SignedDistance(c.a, Xa, c.b, Xb);
      if (r.distance > -1e-4) continue;
      ++penetrating;
      ExpectConsistent(r, 1e-9);
      Isometry3d moved = Xb;
      moved.translation() += (-r.distance + c.tol) * r.n_W;
      EXPECT_GT(SignedDistance(c.a, Xa, c.b, moved).distance, 0.0);
      moved.translation() = Xb.translation() + (-r.distance - c.tol) * r.n_W;
      EXPECT_LT(SignedDistance(c.a, Xa, c.b, moved).distance, 0.0);
    }
    EXPECT_GT(penetrating, 100);
  }
}

TEST(CollisionDistance, HalfSpaceClosedForm) {
  std::mt19937_64 rng(23);
  const Shape box = Shape::Box(Vector3d(0.2, 0.1, 0.3));
  const Shape plane = Shape::HalfSpace();
  for (int i = 0; i < 200; ++i) {
    const Isometry3d Xa = RandomPose(rng, 0.5), Xh = RandomPose(rng, 0.5);
    const DistanceResult r = SignedDistance(box, Xa, plane, Xh);
    // Brute force over the 8 corners: the lowest one along the plane normal.
    const Vector3d n = Xh.linear().col(2);
    double lowest = 1e9;
    for (int k = 0; k < 8; ++k) {
      const Vector3d c((k & 1 ? 1 : -1) * 0.1, (k & 2 ? 1 : -1) * 0.05, (k & 4 ? 1 : -1) * 0.15);
      lowest = std::min(lowest, n.dot(Xa * c - Xh.translation()));
    }
    EXPECT_NEAR(r.distance, lowest, 1e-12);
    ExpectConsistent(r, 1e-12);
    const DistanceResult s = SignedDistance(plane, Xh, box, Xa);
    EXPECT_NEAR(s.distance, lowest, 1e-12);
  }
}

// Two separated cylinders (iiwa14 primitives link_0 / link_3 at a random configuration) on
// which GJK built a nearly flat tetrahedron that the simplex reduction called "inside" by
// rounding; the answer was −0 (touching) where FCL gives 4.7068 mm.
TEST(CollisionDistance, SeparatedCylindersOnANearlyFlatSimplex) {
  const Shape a = Shape::Cylinder(0.139, 0.17), b = Shape::Cylinder(0.092, 0.29);
  // The poses bit for bit as FK gave them (the symptom hangs on the last bits).
  Isometry3d Xa = Isometry3d::Identity(), Xb = Isometry3d::Identity();
  Xa.translation() = Vector3d(-0.014999999999999999, 0, 0.070000000000000007);
  Xb.matrix().topRows<3>() << -0.46192880034599682, 0.22687079887516939, -0.85740971771297914,
      -0.28713364862710317, 0.79033047110645005, 0.54400404188366147, -0.28184632134355786,
      -0.082650417691733383, 0.40249165190294928, -0.80782995923150924, -0.43059403980600253,
      0.19275638642546242;
  const DistanceResult r = SignedDistance(a, Xa, b, Xb);
  EXPECT_NEAR(r.distance, FclDistance(a, Xa, b, Xb, fcl::GST_LIBCCD), 1e-9);
  EXPECT_NEAR(r.distance, 0.0047067917782, 1e-9);
  ExpectConsistent(r, 1e-9);
}

TEST(CollisionDistance, BadInput) {
  EXPECT_THROW(Shape::Sphere(0.0), std::invalid_argument);
  EXPECT_THROW(Shape::Box(Vector3d(1, std::nan(""), 1)), std::invalid_argument);
  EXPECT_THROW(Shape::Capsule(0.1, -1.0), std::invalid_argument);
  const Isometry3d X = Isometry3d::Identity();
  EXPECT_THROW(SignedDistance(Shape::HalfSpace(), X, Shape::HalfSpace(), X), std::invalid_argument);
  const std::vector<Vector3d> flat = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0.5, 0.5, 0}};
  const auto hull = ConvexHullOfPoints(flat, "flat.stl");
  ASSERT_FALSE(hull.ok());
  EXPECT_NE(hull.error().find("flat.stl"), std::string::npos);
  EXPECT_NE(hull.error().find("zero volume"), std::string::npos);
}

}  // namespace
}  // namespace ikopt
