// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// The URDF collision loader (io/collision_loader.h) on the shared Panda (meshes) and iiwa14
// (primitives + meshes) models, mesh path resolution, the allowed-collision rules, and error
// cases; Panda hulls cross-checked against FCL's Convex.
#include <gtest/gtest.h>

#include <fcl/geometry/shape/convex.h>
#include <fcl/narrowphase/distance.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

#include "collision/allowed_pairs.h"
#include "collision/distance.h"
#include "collision/link_distance.h"
#include "io/collision_loader.h"
#include "io/urdf_loader.h"
#include "support/test_support.h"

namespace ikopt {
namespace {

namespace fs = std::filesystem;
using testing::LoadModel;
using testing::ModelPath;

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("ikopt_collision_" + name + "_" +
                                                    std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void WriteFile(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

CollisionLoadOptions NoSampling() {
  CollisionLoadOptions o;
  o.pairs.samples = 0;
  return o;
}

TEST(CollisionLoader, PandaMeshesResolveBesideTheUrdf) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf", "panda/meshes/collision/link0.stl");
  const Skeleton sk = LoadModel("panda/panda.urdf");
  const auto setup = LoadUrdfCollision(ModelPath("panda/panda.urdf"), sk, NoSampling());
  ASSERT_TRUE(setup.ok()) << setup.error();
  const CollisionModel& m = *setup->model;
  // link0..link7 and the hand: one mesh hull each; each finger: 4 boxes (models/panda/SOURCE.txt).
  EXPECT_EQ(m.num_links(), 11);
  for (int i = 0; i <= 7; ++i) {
    const auto e = m.Find("panda_link" + std::to_string(i));
    ASSERT_TRUE(e) << i;
    ASSERT_EQ(m.link(*e).shapes.size(), 1u);
    const Shape& s = m.link(*e).shapes[0].shape;
    EXPECT_EQ(s.type(), ShapeType::kConvex);
    EXPECT_GT(s.hull()->volume, 1e-4);  // m³: link hulls are litres, not mm³ (units are SI)
    EXPECT_LT(s.hull()->volume, 0.05);
    EXPECT_GT(m.link(*e).bounding_radius, 0.05);
    EXPECT_LT(m.link(*e).bounding_radius, 0.4);
  }
  const auto finger = m.Find("panda_leftfinger");
  ASSERT_TRUE(finger);
  EXPECT_EQ(m.link(*finger).shapes.size(), 4u);
  EXPECT_EQ(m.link(*finger).shapes[0].shape.type(), ShapeType::kBox);
  EXPECT_FALSE(m.Find("panda_link8"));  // no geometry
  EXPECT_TRUE(setup->warnings.empty());
  // Pair rules from the topology: joint-connected links are adjacent; link7 and the hand are
  // welded through link8 (fixed joints); the two fingers both hang off the hand (not adjacent).
  const auto id = [&](const char* n) { return *m.Find(n); };
  EXPECT_EQ(setup->allowed.Reason(id("panda_link0"), id("panda_link1")), DisableReason::kAdjacent);
  EXPECT_EQ(setup->allowed.Reason(id("panda_link7"), id("panda_hand")), DisableReason::kRigid);
  EXPECT_EQ(setup->allowed.Reason(id("panda_hand"), id("panda_leftfinger")),
            DisableReason::kAdjacent);
  EXPECT_EQ(setup->allowed.Reason(id("panda_link6"), id("panda_hand")), DisableReason::kAdjacent);
  EXPECT_FALSE(setup->allowed.IsDisabled(id("panda_link1"), id("panda_link5")));
  // The default-pose rule: exactly the checked pairs that overlap at the default configuration
  // (the closed fingers touch there) are disabled as "default"; with the rule off they are
  // checked, and every other pair's reason is the same.
  EXPECT_EQ(setup->allowed.Reason(id("panda_leftfinger"), id("panda_rightfinger")),
            DisableReason::kDefault);
  CollisionLoadOptions keep = NoSampling();
  keep.pairs.default_pose = false;
  const auto all = LoadUrdfCollision(ModelPath("panda/panda.urdf"), sk, keep);
  ASSERT_TRUE(all.ok()) << all.error();
  Kinematics kin(sk);
  kin.Update(DefaultConfiguration(sk));
  int defaults = 0;
  for (const auto& [a, b] : all->allowed.CheckedPairs()) {
    const double d = LinkDistance(m, a, b, kin).distance;
    EXPECT_EQ(setup->allowed.IsDisabled(a, b), d < 0.0) << m.link(a).link << " / " << m.link(b).link;
    if (d < 0.0) {
      EXPECT_EQ(setup->allowed.Reason(a, b), DisableReason::kDefault);
      ++defaults;
    }
  }
  EXPECT_GT(defaults, 0);
  EXPECT_EQ(setup->allowed.CheckedPairs().size() + defaults, all->allowed.CheckedPairs().size());
}

TEST(AllowedPairs, DefaultConfigurationIsZeroOrMidLimits) {
  // 0 inside the limits; the middle of finite limits that exclude 0; the finite bound of a
  // half-bounded DOF that excludes 0.
  SkeletonBuilder b("three");
  b.AddLink("l0").AddLink("l1").AddLink("l2").AddLink("l3");
  const auto joint = [&](const char* name, JointType type, const char* parent, const char* child,
                         double lower, double upper) {
    JointSpec js;
    js.name = name;
    js.type = type;
    js.parent_link = parent;
    js.child_link = child;
    js.lower = lower;
    js.upper = upper;
    b.AddJoint(js);
  };
  joint("a", JointType::kRevolute, "l0", "l1", -1.0, 2.0);
  joint("b", JointType::kRevolute, "l1", "l2", -3.0, -1.0);
  joint("c", JointType::kPrismatic, "l2", "l3", 0.5, std::numeric_limits<double>::infinity());
  const Skeleton sk = b.Build();
  const Eigen::VectorXd q = DefaultConfiguration(sk);
  ASSERT_EQ(q.size(), 3);
  EXPECT_EQ(q[*sk.FindDof("a")], 0.0);
  EXPECT_EQ(q[*sk.FindDof("b")], -2.0);
  EXPECT_EQ(q[*sk.FindDof("c")], 0.5);
}

TEST(CollisionLoader, PandaHullsAgreeWithFclConvex) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf", "panda/meshes/collision/link0.stl");
  const Skeleton sk = LoadModel("panda/panda.urdf");
  const auto setup = LoadUrdfCollision(ModelPath("panda/panda.urdf"), sk, NoSampling());
  ASSERT_TRUE(setup.ok()) << setup.error();
  const CollisionModel& m = *setup->model;
  auto fcl_convex = [](const Shape& s) {
    auto v = std::make_shared<std::vector<Eigen::Vector3d>>(s.hull()->vertices);
    auto f = std::make_shared<std::vector<int>>();
    for (const auto& t : s.hull()->faces) f->insert(f->end(), {3, t[0], t[1], t[2]});
    return std::make_shared<fcl::Convexd>(v, static_cast<int>(s.hull()->faces.size()), f);
  };
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Shape& a = m.link(*m.Find("panda_link3")).shapes[0].shape;
  const Shape& b = m.link(*m.Find("panda_link5")).shapes[0].shape;
  fcl::CollisionObjectd oa(fcl_convex(a)), ob(fcl_convex(b));
  int checked = 0;
  double worst = 0.0;
  for (int i = 0; i < 1000; ++i) {
    Eigen::Isometry3d Xa = Eigen::Isometry3d::Identity(), Xb = Eigen::Isometry3d::Identity();
    Xa.linear() = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
    Xb.linear() = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
    Xb.translation() = 0.5 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    const DistanceResult r = SignedDistance(a, Xa, b, Xb);
    if (r.distance < 1e-3) continue;
    oa.setTransform(Xa);
    ob.setTransform(Xb);
    fcl::DistanceRequestd request;
    request.gjk_solver_type = fcl::GST_LIBCCD;
    request.distance_tolerance = 1e-12;
    fcl::DistanceResultd result;
    fcl::distance(&oa, &ob, request, result);
    worst = std::max(worst, std::abs(result.min_distance - r.distance));
    ++checked;
  }
  EXPECT_GT(checked, 200);
  EXPECT_LE(worst, 1e-9);
  ::testing::Test::RecordProperty("panda_link3_link5_max_error_m", std::to_string(worst * 1e12) + "e-12");
}

TEST(CollisionLoader, Iiwa14PrimitivesAndObjMeshes) {
  IKOPT_SKIP_WITHOUT_MODELS("iiwa14/iiwa14_primitive_collision.urdf",
                            "iiwa14/meshes/iiwa14/collision/link_7.obj");
  const Skeleton sk = LoadModel("iiwa14/iiwa14_primitive_collision.urdf");
  const auto setup =
      LoadUrdfCollision(ModelPath("iiwa14/iiwa14_primitive_collision.urdf"), sk, NoSampling());
  ASSERT_TRUE(setup.ok()) << setup.error();
  const CollisionModel& m = *setup->model;
  EXPECT_EQ(m.num_links(), 8);  // iiwa_link_0..7, one <collision> each
  const auto l0 = m.Find("iiwa_link_0");
  ASSERT_TRUE(l0);
  const PlacedShape& c = m.link(*l0).shapes[0];
  EXPECT_EQ(c.shape.type(), ShapeType::kCylinder);
  EXPECT_DOUBLE_EQ(c.shape.radius(), 0.139);
  EXPECT_DOUBLE_EQ(c.shape.half_length(), 0.085);
  EXPECT_TRUE(c.X_LS.translation().isApprox(Eigen::Vector3d(-0.015, 0, 0.07)));
  EXPECT_EQ(m.link(*m.Find("iiwa_link_7")).shapes[0].shape.type(), ShapeType::kConvex);
}

TEST(CollisionLoader, ModelWithoutCollisionElementsIsEmpty) {
  IKOPT_SKIP_WITHOUT_MODELS("iiwa14/iiwa14_no_collision.urdf");
  const Skeleton sk = LoadModel("iiwa14/iiwa14_no_collision.urdf");
  const auto setup = LoadUrdfCollision(ModelPath("iiwa14/iiwa14_no_collision.urdf"), sk);
  ASSERT_TRUE(setup.ok()) << setup.error();
  EXPECT_EQ(setup->model->num_links(), 0);
  EXPECT_TRUE(setup->allowed.CheckedPairs().empty());
}

TEST(CollisionLoader, PackagePathRules) {
  const fs::path dir = TempDir("packages");
  WriteFile(dir / "pkgs/mypkg/meshes/a.stl", "x");
  WriteFile(dir / "flat/meshes/b.stl", "x");
  WriteFile(dir / "robot/meshes/c.stl", "x");
  const std::string base = (dir / "robot").string();
  const std::vector<std::string> paths = {(dir / "pkgs").string(), (dir / "flat").string()};
  auto r = ResolveMeshPath("package://mypkg/meshes/a.stl", base, paths);
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_EQ(fs::path(*r), dir / "pkgs/mypkg/meshes/a.stl");  // DIR/NAME/REST
  r = ResolveMeshPath("package://other/meshes/b.stl", base, paths);
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_EQ(fs::path(*r), dir / "flat/meshes/b.stl");  // DIR/REST
  r = ResolveMeshPath("package://other/deep/prefix/meshes/c.stl", base, paths);
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_EQ(fs::path(*r), dir / "robot/meshes/c.stl");  // URDF folder + longest suffix
  r = ResolveMeshPath("meshes/c.stl", base, {});
  ASSERT_TRUE(r.ok()) << r.error();
  r = ResolveMeshPath("package://other/meshes/missing.stl", base, paths);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("tried: "), std::string::npos);
  EXPECT_NE(r.error().find((dir / "flat/meshes/missing.stl").string()), std::string::npos);
  // IKOPT_PACKAGE_PATH, colon-separated, after the explicit directories.
  ::setenv("IKOPT_PACKAGE_PATH", ("/nonexistent:" + (dir / "pkgs").string()).c_str(), 1);
  const auto all = PackagePathsWithEnvironment({"/explicit"});
  ::unsetenv("IKOPT_PACKAGE_PATH");
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[0], "/explicit");
  EXPECT_EQ(all[2], (dir / "pkgs").string());
  fs::remove_all(dir);
}

const char* kTwoLinkUrdf = R"(<robot name="two">
  <link name="base"><collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
  <link name="arm"><collision><origin xyz="0 0 0.3"/><geometry>MESH</geometry></collision></link>
  <joint name="j" type="revolute"><parent link="base"/><child link="arm"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>)";

std::string TwoLink(const std::string& mesh) {
  std::string s = kTwoLinkUrdf;
  s.replace(s.find("MESH"), 4, mesh);
  return s;
}

TEST(CollisionLoader, MissingMeshIsAnErrorNamingLinkAndPaths) {
  const fs::path dir = TempDir("missing");
  const std::string xml = TwoLink(R"(<mesh filename="package://p/nothing.stl"/>)");
  const auto sk = LoadUrdfString(xml, "two.urdf");
  ASSERT_TRUE(sk.ok()) << sk.error();
  const auto r = LoadUrdfCollisionString(xml, "two.urdf", dir.string(), *sk, NoSampling());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("two.urdf: link 'arm'"), std::string::npos) << r.error();
  EXPECT_NE(r.error().find((dir / "nothing.stl").string()), std::string::npos) << r.error();
  EXPECT_EQ(r.error().find('\n'), std::string::npos);
  CollisionLoadOptions ignore = NoSampling();
  ignore.ignore_missing_meshes = true;
  const auto w = LoadUrdfCollisionString(xml, "two.urdf", dir.string(), *sk, ignore);
  ASSERT_TRUE(w.ok()) << w.error();
  ASSERT_EQ(w->warnings.size(), 1u);
  EXPECT_NE(w->warnings[0].find("link 'arm'"), std::string::npos);
  EXPECT_EQ(w->model->num_links(), 1);  // base only
  fs::remove_all(dir);
}

TEST(CollisionLoader, FlatMeshIsAnErrorNamingTheFile) {
  const fs::path dir = TempDir("flat");
  WriteFile(dir / "flat.stl",
            "solid flat\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
            "vertex 0 1 0\nendloop\nendfacet\nfacet normal 0 0 1\nouter loop\nvertex 1 0 0\n"
            "vertex 1 1 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid flat\n");
  const std::string xml = TwoLink(R"(<mesh filename="flat.stl"/>)");
  const auto sk = LoadUrdfString(xml, "two.urdf");
  ASSERT_TRUE(sk.ok());
  const auto r = LoadUrdfCollisionString(xml, "two.urdf", dir.string(), *sk, NoSampling());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("flat.stl"), std::string::npos) << r.error();
  EXPECT_NE(r.error().find("zero volume"), std::string::npos) << r.error();
  fs::remove_all(dir);
}

TEST(CollisionLoader, CapsulesAreReadAndUnknownShapesWarned) {
  const std::string xml = R"(<robot name="c">
  <link name="base"><collision><origin xyz="0 0 0.5" rpy="1.5707963267948966 0 0"/>
    <geometry><capsule radius="0.05" length="0.4"/></geometry></collision>
    <collision><geometry><cone radius="1"/></geometry></collision></link>
  <link name="arm"><collision><geometry><sphere radius="0.1"/></geometry></collision></link>
  <joint name="j" type="revolute"><parent link="base"/><child link="arm"/>
    <origin xyz="1 0 0"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>)";
  const auto sk = LoadUrdfString(xml, "c.urdf");
  ASSERT_TRUE(sk.ok()) << sk.error();
  const auto r = LoadUrdfCollisionString(xml, "c.urdf", ".", *sk, NoSampling());
  ASSERT_TRUE(r.ok()) << r.error();
  const auto base = r->model->Find("base");
  ASSERT_TRUE(base);
  ASSERT_EQ(r->model->link(*base).shapes.size(), 1u);
  const PlacedShape& c = r->model->link(*base).shapes[0];
  EXPECT_EQ(c.shape.type(), ShapeType::kCapsule);
  EXPECT_DOUBLE_EQ(c.shape.radius(), 0.05);
  EXPECT_DOUBLE_EQ(c.shape.half_length(), 0.2);
  // rpy (π/2, 0, 0): the capsule's z axis along −y of the link.
  EXPECT_TRUE((c.X_LS.linear().col(2) - Eigen::Vector3d(0, -1, 0)).norm() < 1e-12);
  EXPECT_TRUE(c.X_LS.translation().isApprox(Eigen::Vector3d(0, 0, 0.5)));
  ASSERT_EQ(r->warnings.size(), 1u);
  EXPECT_NE(r->warnings[0].find("c.urdf: link 'base': line 4: <cone>: unsupported"),
            std::string::npos)
      << r->warnings[0];
  // The capsule's core is the segment (0, ±0.2, 0.5) and the arm's sphere is centred at
  // (1, 0, 0): closest core point (0, 0, 0.5), distance √(1 + 0.25) − 0.05 − 0.1.
  Kinematics kin(*sk);
  kin.Update(Eigen::VectorXd::Zero(sk->num_dofs()));
  EXPECT_NEAR(LinkDistance(*r->model, *base, *r->model->Find("arm"), kin).distance,
              std::sqrt(1.25) - 0.15, 1e-12);
  const std::string bad = R"(<robot name="c"><link name="base"><collision><geometry>
    <capsule radius="0.05"/></geometry></collision></link></robot>)";
  const auto sk2 = LoadUrdfString(bad, "bad.urdf");
  ASSERT_TRUE(sk2.ok());
  const auto e = LoadUrdfCollisionString(bad, "bad.urdf", ".", *sk2, NoSampling());
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.error().find("bad.urdf: link 'base': line 2: <capsule>: needs numeric radius and length"),
            std::string::npos)
      << e.error();
}

TEST(CollisionLoader, SrdfAndIgnorePairsAndSamplingAreReproducible) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf", "panda/meshes/collision/link0.stl");
  const fs::path dir = TempDir("srdf");
  WriteFile(dir / "panda.srdf", R"(<robot name="panda">
  <disable_collisions link1="panda_link1" link2="panda_link4" reason="Never"/>
  <disable_collisions link1="panda_link8" link2="panda_link2" reason="no geometry on link8"/>
</robot>)");
  const Skeleton sk = LoadModel("panda/panda.urdf");
  CollisionLoadOptions o = NoSampling();
  o.srdf_path = (dir / "panda.srdf").string();
  o.ignore_pairs = {{"panda_link2", "panda_link6"}};
  const auto s = LoadUrdfCollision(ModelPath("panda/panda.urdf"), sk, o);
  ASSERT_TRUE(s.ok()) << s.error();
  const auto& m = *s->model;
  EXPECT_EQ(s->allowed.Reason(*m.Find("panda_link1"), *m.Find("panda_link4")), DisableReason::kSrdf);
  EXPECT_EQ(s->allowed.Reason(*m.Find("panda_link2"), *m.Find("panda_link6")), DisableReason::kUser);
  // An unknown link in the SRDF: error naming the file, line and link.
  WriteFile(dir / "bad.srdf", "<robot name=\"p\">\n<disable_collisions link1=\"panda_link1\" "
                              "link2=\"nope\"/>\n</robot>\n");
  o.srdf_path = (dir / "bad.srdf").string();
  const auto bad = LoadUrdfCollision(ModelPath("panda/panda.urdf"), sk, o);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().find("bad.srdf: line 2: unknown link 'nope'"), std::string::npos)
      << bad.error();
  // Random sampling: deterministic for a seed; some pairs never collide, none is always in
  // collision on the Panda, and adjacent pairs keep their first reason.
  CollisionLoadOptions sampled;
  sampled.pairs.samples = 200;
  sampled.pairs.seed = 5;
  const auto s1 = LoadUrdfCollision(ModelPath("panda/panda.urdf"), sk, sampled);
  const auto s2 = LoadUrdfCollision(ModelPath("panda/panda.urdf"), sk, sampled);
  ASSERT_TRUE(s1.ok() && s2.ok());
  ASSERT_EQ(s1->allowed.disabled().size(), s2->allowed.disabled().size());
  int never = 0;
  for (size_t i = 0; i < s1->allowed.disabled().size(); ++i) {
    EXPECT_EQ(s1->allowed.disabled()[i].a, s2->allowed.disabled()[i].a);
    EXPECT_EQ(s1->allowed.disabled()[i].reason, s2->allowed.disabled()[i].reason);
    never += s1->allowed.disabled()[i].reason == DisableReason::kNever;
  }
  EXPECT_GT(never, 0);
  EXPECT_FALSE(s1->allowed.CheckedPairs().empty());
  EXPECT_EQ(s1->allowed.Reason(*m.Find("panda_link0"), *m.Find("panda_link1")),
            DisableReason::kAdjacent);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ikopt
