// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "io/goal_file.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <stdexcept>

#include "collision/mesh_hull.h"
#include "io/json_document.h"
#include "io/json_fields.h"
#include "io/option_fields.h"
#include "objectives/aim_goal.h"
#include "objectives/banded_goal.h"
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
#include "solver/solver_names.h"

namespace ikopt {
namespace {

using json = nlohmann::json;
constexpr double kInf = std::numeric_limits<double>::infinity();

using json_fields::Bool;
using json_fields::CheckKeys;
using json_fields::Fail;
using json_fields::Find;
using json_fields::Index;
using json_fields::Integer;
using json_fields::NonNegative;
using json_fields::Number;
using json_fields::NumberOrNull;
using json_fields::Numbers;
using json_fields::Positive;
using json_fields::Quote;
using json_fields::Required;
using json_fields::RequireObject;
using json_fields::String;
using json_fields::Sub;
using json_fields::Vec3;

// ---- typed field readers -------------------------------------------------------------------
Eigen::Vector3d OptionalVec3(const json& obj, const std::string& path, const char* key,
                             const Eigen::Vector3d& fallback = Eigen::Vector3d::Zero()) {
  const json* j = Find(obj, key);
  return j ? Vec3(*j, Sub(path, key)) : fallback;
}

// ---- context -------------------------------------------------------------------------------
struct Context {
  const Skeleton& skeleton;
  const Problem& problem;                    // bounds and seed are read before the goals
  const GoalFileOptions* options = nullptr;  // collision model, goal-file folder
};

FrameId Frame(const Context& cx, const json& obj, const std::string& path, const char* key) {
  const std::string p = Sub(path, key);
  const std::string name = String(Required(obj, path, key), p);
  const auto f = cx.skeleton.FindFrame(name);
  if (!f) Fail(p, "unknown frame " + Quote(name));
  return *f;
}

int Dof(const Context& cx, const std::string& name, const std::string& path) {
  const auto i = cx.skeleton.FindDof(name);
  if (!i) Fail(path, "unknown joint " + Quote(name));
  return *i;
}

// A per-DOF vector: an array of num_dofs numbers, or an object {"dof name": value} over `base`.
Eigen::VectorXd DofVector(const Context& cx, const json& j, const std::string& path,
                          const Eigen::VectorXd& base) {
  const int n = cx.skeleton.num_dofs();
  if (j.is_array()) return Numbers(j, path, n);
  if (!j.is_object()) {
    Fail(path, "expected an object {\"joint\": value} or " + std::to_string(n) + " numbers");
  }
  Eigen::VectorXd v = base;
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string p = Sub(path, it.key());
    v[Dof(cx, it.key(), p)] = Number(it.value(), p);
  }
  return v;
}

// An orientation: exactly one of "quaternion_xyzw": [x, y, z, w], "rpy": [roll, pitch, yaw]
// (rad, URDF convention R = Rz(yaw) Ry(pitch) Rx(roll)), "matrix": [[r00, r01, r02], ...].
Eigen::Matrix3d Orientation(const json& obj, const std::string& path) {
  RequireObject(obj, path);
  const json* q = Find(obj, "quaternion_xyzw");
  const json* rpy = Find(obj, "rpy");
  const json* m = Find(obj, "matrix");
  if ((q != nullptr) + (rpy != nullptr) + (m != nullptr) != 1) {
    Fail(path, "expected exactly one of quaternion_xyzw, rpy, matrix");
  }
  if (q) {
    const std::string p = Sub(path, "quaternion_xyzw");
    const Eigen::VectorXd v = Numbers(*q, p, 4);
    Eigen::Quaterniond quat(v[3], v[0], v[1], v[2]);
    if (std::abs(quat.norm() - 1.0) > 1e-3) Fail(p, "not a unit quaternion (norm off by > 1e-3)");
    return quat.normalized().toRotationMatrix();
  }
  if (rpy) {
    const Eigen::Vector3d a = Vec3(*rpy, Sub(path, "rpy"));
    return (Eigen::AngleAxisd(a.z(), Eigen::Vector3d::UnitZ()) *
            Eigen::AngleAxisd(a.y(), Eigen::Vector3d::UnitY()) *
            Eigen::AngleAxisd(a.x(), Eigen::Vector3d::UnitX()))
        .toRotationMatrix();
  }
  const std::string p = Sub(path, "matrix");
  if (!m->is_array() || m->size() != 3) Fail(p, "expected 3 rows of 3 numbers");
  Eigen::Matrix3d R;
  for (int r = 0; r < 3; ++r) R.row(r) = Vec3((*m)[r], Index(p, r)).transpose();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 ||
      R.determinant() < 0.0) {
    Fail(p, "not a proper rotation matrix");
  }
  return R;
}

// A pose: {"position": [x, y, z]} plus an orientation key (see Orientation); orientation
// defaults to identity when `orientation_optional`.
Eigen::Isometry3d Pose(const json& obj, const std::string& path, bool orientation_optional) {
  RequireObject(obj, path);
  CheckKeys(obj, path, {"position", "quaternion_xyzw", "rpy", "matrix"});
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = orientation_optional
                        ? OptionalVec3(obj, path, "position")
                        : Vec3(Required(obj, path, "position"), Sub(path, "position"));
  const bool has_rotation = Find(obj, "quaternion_xyzw") || Find(obj, "rpy") || Find(obj, "matrix");
  if (has_rotation || !orientation_optional) {
    json rot = json::object();
    for (const char* k : {"quaternion_xyzw", "rpy", "matrix"}) {
      if (const json* v = Find(obj, k)) rot[k] = *v;
    }
    X.linear() = Orientation(rot, path);
  }
  return X;
}

// ---- the goal types ------------------------------------------------------------------------
// Keys every top-level goal may have besides its own.
const std::initializer_list<const char*> kCommonKeys = {
    "type",     "name",   "weight", "hard", "tolerance", "position_tolerance", "rotation_tolerance",
    "priority", "comment"};
// Keys an inner goal (of "banded") may have besides its own.
const std::initializer_list<const char*> kInnerKeys = {"type", "comment"};

using GoalParser = ObjectivePtr (*)(const Context&, const json&, const std::string&,
                                    std::initializer_list<const char*>);

ObjectivePtr ParsePosition(const Context& cx, const json& g, const std::string& path,
                           std::initializer_list<const char*> common) {
  CheckKeys(g, path, {"frame", "target", "point"}, common);
  const FrameId f = Frame(cx, g, path, "frame");
  return std::make_shared<PositionGoal>(cx.skeleton, f,
                                        Vec3(Required(g, path, "target"), Sub(path, "target")),
                                        OptionalVec3(g, path, "point"));
}

ObjectivePtr ParseOrientation(const Context& cx, const json& g, const std::string& path,
                              std::initializer_list<const char*> common) {
  CheckKeys(g, path, {"frame", "target"}, common);
  const FrameId f = Frame(cx, g, path, "frame");
  return std::make_shared<OrientationGoal>(
      cx.skeleton, f, Orientation(Required(g, path, "target"), Sub(path, "target")));
}

ObjectivePtr ParseVectorPair(const Context& cx, const json& g, const std::string& path,
                             std::initializer_list<const char*> common) {
  CheckKeys(g, path, {"frame", "target"}, common);
  const FrameId f = Frame(cx, g, path, "frame");
  return std::make_shared<VectorPairOrientationGoal>(
      cx.skeleton, f, Orientation(Required(g, path, "target"), Sub(path, "target")));
}

ObjectivePtr ParsePose(const Context& cx, const json& g, const std::string& path,
                       std::initializer_list<const char*> common) {
  CheckKeys(g, path, {"frame", "target", "length_scale", "offset"}, common);
  const FrameId f = Frame(cx, g, path, "frame");
  const Eigen::Isometry3d X_WT = Pose(Required(g, path, "target"), Sub(path, "target"), false);
  const json* L = Find(g, "length_scale");
  const json* off = Find(g, "offset");
  // Without "length_scale", PoseGoal's own default (one source of truth).
  const double scale =
      L ? Positive(*L, Sub(path, "length_scale")) : PoseGoal(cx.skeleton, f, X_WT).length_scale();
  return std::make_shared<PoseGoal>(
      cx.skeleton, f, X_WT, scale,
      off ? Pose(*off, Sub(path, "offset"), true) : Eigen::Isometry3d::Identity());
}

ObjectivePtr ParseAim(const Context& cx, const json& g, const std::string& path,
                      std::initializer_list<const char*> common) {
  CheckKeys(g, path, {"frame", "axis", "target", "point"}, common);
  const FrameId f = Frame(cx, g, path, "frame");
  return std::make_shared<AimGoal>(
      cx.skeleton, f, Vec3(Required(g, path, "axis"), Sub(path, "axis")),
      Vec3(Required(g, path, "target"), Sub(path, "target")), OptionalVec3(g, path, "point"));
}

ObjectivePtr ParseDirection(const Context& cx, const json& g, const std::string& path,
                            std::initializer_list<const char*> common) {
  CheckKeys(g, path, {"frame", "axis", "direction"}, common);
  const FrameId f = Frame(cx, g, path, "frame");
  return std::make_shared<DirectionGoal>(
      cx.skeleton, f, Vec3(Required(g, path, "axis"), Sub(path, "axis")),
      Vec3(Required(g, path, "direction"), Sub(path, "direction")));
}

ObjectivePtr ParseLine(const Context& cx, const json& g, const std::string& path,
                       std::initializer_list<const char*> common) {
  CheckKeys(g, path, {"frame", "origin", "direction", "point"}, common);
  const FrameId f = Frame(cx, g, path, "frame");
  return std::make_shared<LineGoal>(
      cx.skeleton, f, Vec3(Required(g, path, "origin"), Sub(path, "origin")),
      Vec3(Required(g, path, "direction"), Sub(path, "direction")), OptionalVec3(g, path, "point"));
}

// Plane and half-space: "normal" and either "offset" (c) or "origin" (a point on the plane).
double PlaneOffset(const json& g, const std::string& path, const Eigen::Vector3d& n) {
  const json* c = Find(g, "offset");
  const json* o = Find(g, "origin");
  if ((c != nullptr) == (o != nullptr)) Fail(path, "expected exactly one of offset, origin");
  if (c) return Number(*c, Sub(path, "offset"));
  const double len = n.norm();
  return len > 0.0 ? n.dot(Vec3(*o, Sub(path, "origin"))) / len : 0.0;
}

ObjectivePtr ParsePlane(const Context& cx, const json& g, const std::string& path,
                        std::initializer_list<const char*> common) {
  CheckKeys(g, path, {"frame", "normal", "offset", "origin", "point"}, common);
  const FrameId f = Frame(cx, g, path, "frame");
  const Eigen::Vector3d n = Vec3(Required(g, path, "normal"), Sub(path, "normal"));
  return std::make_shared<PlaneGoal>(cx.skeleton, f, n, PlaneOffset(g, path, n),
                                     OptionalVec3(g, path, "point"));
}

ObjectivePtr ParseHalfSpace(const Context& cx, const json& g, const std::string& path,
                            std::initializer_list<const char*> common) {
  CheckKeys(g, path, {"frame", "normal", "offset", "origin", "point"}, common);
  const FrameId f = Frame(cx, g, path, "frame");
  const Eigen::Vector3d n = Vec3(Required(g, path, "normal"), Sub(path, "normal"));
  return std::make_shared<HalfSpaceGoal>(cx.skeleton, f, n, PlaneOffset(g, path, n),
                                         OptionalVec3(g, path, "point"));
}

ObjectivePtr ParseDistance(const Context& cx, const json& g, const std::string& path,
                           std::initializer_list<const char*> common) {
  CheckKeys(g, path, {"frame", "point", "other_frame", "other_point", "distance", "min", "max"},
            common);
  const FrameId a = Frame(cx, g, path, "frame");
  const FrameId b = Frame(cx, g, path, "other_frame");
  double lo = 0.0, hi = kInf;
  if (const json* d = Find(g, "distance")) {
    if (Find(g, "min") || Find(g, "max")) Fail(Sub(path, "distance"), "give distance or min/max");
    lo = hi = NonNegative(*d, Sub(path, "distance"));
  } else {
    const json* mn = Find(g, "min");
    const json* mx = Find(g, "max");
    if (!mn && !mx) Fail(path, "expected distance, or min and/or max");
    if (mn) lo = NonNegative(*mn, Sub(path, "min"));
    if (mx) hi = NonNegative(*mx, Sub(path, "max"));
    if (hi < lo) Fail(Sub(path, "max"), "must be >= min");
  }
  return std::make_shared<DistanceGoal>(cx.skeleton, a, OptionalVec3(g, path, "point"), b,
                                        OptionalVec3(g, path, "other_point"), lo, hi);
}

ObjectivePtr ParseGoalObject(const Context& cx, const json& g, const std::string& path,
                             std::initializer_list<const char*> common);

ObjectivePtr ParseBanded(const Context& cx, const json& g, const std::string& path,
                         std::initializer_list<const char*> common) {
  CheckKeys(g, path, {"goal", "band", "lower", "upper"}, common);
  const std::string ip = Sub(path, "goal");
  ObjectivePtr inner = ParseGoalObject(cx, Required(g, path, "goal"), ip, kInnerKeys);
  const int m = inner->num_residuals();
  const json* band = Find(g, "band");
  const json* lower = Find(g, "lower");
  const json* upper = Find(g, "upper");
  if (band) {
    if (lower || upper) Fail(Sub(path, "band"), "give band or lower/upper, not both");
    const std::string bp = Sub(path, "band");
    Eigen::VectorXd b = band->is_number() ? Eigen::VectorXd::Constant(m, NonNegative(*band, bp))
                                          : Numbers(*band, bp, m);
    for (int i = 0; i < m; ++i) {
      if (b[i] < 0.0) Fail(Index(bp, i), "must be >= 0");
    }
    return std::make_shared<BandedGoal>(inner, b);
  }
  if (!lower && !upper) Fail(path, "expected band, or lower and/or upper");
  auto bounds = [&](const json* j, const char* key, double fallback) {
    Eigen::VectorXd v = Eigen::VectorXd::Constant(m, fallback);
    if (!j) return v;
    const std::string p = Sub(path, key);
    if (!j->is_array() || static_cast<int>(j->size()) != m) {
      Fail(p, "expected " + std::to_string(m) + " numbers (or null for unbounded)");
    }
    for (int i = 0; i < m; ++i) v[i] = NumberOrNull((*j)[i], Index(p, i), fallback);
    return v;
  };
  const Eigen::VectorXd lo = bounds(lower, "lower", -kInf), hi = bounds(upper, "upper", kInf);
  for (int i = 0; i < m; ++i) {
    if (lo[i] > hi[i]) Fail(Index(Sub(path, "upper"), i), "must be >= lower");
  }
  return std::make_shared<BandedGoal>(inner, lo, hi);
}

ObjectivePtr ParseSupportPolygon(const Context& cx, const json& g, const std::string& path,
                                 std::initializer_list<const char*> common) {
  CheckKeys(g, path, {"polygon", "root", "up", "height"}, common);
  const std::string pp = Sub(path, "polygon");
  const json& poly = Required(g, path, "polygon");
  if (!poly.is_array()) Fail(pp, "expected an array of [x, y, z] points");
  if (poly.size() < 3) Fail(pp, "needs at least 3 points, got " + std::to_string(poly.size()));
  std::vector<Eigen::Vector3d> points;
  for (size_t k = 0; k < poly.size(); ++k) points.push_back(Vec3(poly[k], Index(pp, k)));
  std::optional<FrameId> root;
  if (Find(g, "root")) root = Frame(cx, g, path, "root");
  std::optional<double> height;
  if (const json* h = Find(g, "height")) height = Number(*h, Sub(path, "height"));
  return std::make_shared<SupportPolygonGoal>(
      cx.skeleton, points, root, OptionalVec3(g, path, "up", Eigen::Vector3d::UnitZ()), height);
}

// Posture and smoothness stiffness: a number (every DOF), an object by DOF name over
// "default_stiffness" (default 1), or num_dofs numbers.
Eigen::VectorXd Stiffness(const Context& cx, const json& g, const std::string& path) {
  const int n = cx.skeleton.num_dofs();
  double fallback = 1.0;
  if (const json* d = Find(g, "default_stiffness")) {
    fallback = NonNegative(*d, Sub(path, "default_stiffness"));
  }
  const json* k = Find(g, "stiffness");
  if (!k) return Eigen::VectorXd::Constant(n, fallback);
  const std::string kp = Sub(path, "stiffness");
  if (k->is_number()) return Eigen::VectorXd::Constant(n, NonNegative(*k, kp));
  Eigen::VectorXd v = DofVector(cx, *k, kp, Eigen::VectorXd::Constant(n, fallback));
  for (int i = 0; i < n; ++i) {
    if (v[i] < 0.0) {
      Fail(k->is_array() ? Index(kp, i) : Sub(kp, cx.skeleton.dof_name(i)), "must be >= 0");
    }
  }
  return v;
}

ObjectivePtr ParsePosture(const Context& cx, const json& g, const std::string& path,
                          std::initializer_list<const char*> common) {
  CheckKeys(g, path, {"rest", "stiffness", "default_stiffness"}, common);
  const Eigen::VectorXd mid = cx.skeleton.MidConfiguration();
  const json* rest = Find(g, "rest");
  return std::make_shared<PostureGoal>(cx.skeleton,
                                       rest ? DofVector(cx, *rest, Sub(path, "rest"), mid) : mid,
                                       Stiffness(cx, g, path));
}

ObjectivePtr ParseSmoothness(const Context& cx, const json& g, const std::string& path,
                             std::initializer_list<const char*> common) {
  CheckKeys(g, path, {"previous", "stiffness", "default_stiffness"}, common);
  const Eigen::VectorXd& seed = cx.problem.seed();
  const json* prev = Find(g, "previous");
  return std::make_shared<SmoothnessGoal>(
      cx.skeleton, prev ? DofVector(cx, *prev, Sub(path, "previous"), seed) : seed,
      Stiffness(cx, g, path));
}

ObjectivePtr ParseJointLimitAvoidance(const Context& cx, const json& g, const std::string& path,
                                      std::initializer_list<const char*> common) {
  CheckKeys(g, path, {"margin", "stiffness", "joints"}, common);
  const json* margin = Find(g, "margin");
  const json* k = Find(g, "stiffness");
  std::vector<std::string> names;
  if (const json* js = Find(g, "joints")) {
    const std::string jp = Sub(path, "joints");
    if (!js->is_array()) Fail(jp, "expected an array of joint names");
    for (size_t i = 0; i < js->size(); ++i) {
      names.push_back(String((*js)[i], Index(jp, i)));
      Dof(cx, names.back(), Index(jp, i));
    }
  }
  return std::make_shared<JointLimitAvoidanceGoal>(
      cx.skeleton, cx.problem.bounds().lower(), cx.problem.bounds().upper(),
      margin ? Number(*margin, Sub(path, "margin")) : 0.1,
      k ? Positive(*k, Sub(path, "stiffness")) : 1.0, names);
}

// ---- collision (objectives/collision_goal.h) -------------------------------------------------
// An obstacle: {"shape": sphere|box|capsule|cylinder|half_space|mesh, "name", "link", sizes,
// "position" or "pose"}; half_space: "normal" and "offset" ({x : n̂ᵀx ≤ offset}, n̂ = n/|n|).
CollisionObstacle ParseObstacle(const Context& cx, const json& o, const std::string& path,
                                int index) {
  RequireObject(o, path);
  const std::string shape = String(Required(o, path, "shape"), Sub(path, "shape"));
  const std::initializer_list<const char*> common = {"shape", "name", "link", "comment"};
  CollisionObstacle ob;
  ob.name = Find(o, "name") ? String(*Find(o, "name"), Sub(path, "name"))
                            : "obstacle[" + std::to_string(index) + "]";
  auto placement = [&]() {
    const json* pos = Find(o, "position");
    const json* pose = Find(o, "pose");
    if (pos && pose) Fail(path, "give position or pose, not both");
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    if (pos) X.translation() = Vec3(*pos, Sub(path, "position"));
    if (pose) X = Pose(*pose, Sub(path, "pose"), true);
    return X;
  };
  if (shape == "sphere") {
    CheckKeys(o, path, {"radius", "position", "pose"}, common);
    ob.shape = Shape::Sphere(Positive(Required(o, path, "radius"), Sub(path, "radius")));
    ob.X_PS = placement();
  } else if (shape == "box") {
    CheckKeys(o, path, {"size", "position", "pose"}, common);
    const std::string sp = Sub(path, "size");
    const json& size = Required(o, path, "size");
    if (!size.is_array() || size.size() != 3) Fail(sp, "expected 3 numbers");
    Eigen::Vector3d v;
    for (int k = 0; k < 3; ++k) v[k] = Positive(size[k], Index(sp, k));
    ob.shape = Shape::Box(v);
    ob.X_PS = placement();
  } else if (shape == "capsule" || shape == "cylinder") {
    CheckKeys(o, path, {"radius", "length", "position", "pose"}, common);
    const double r = Positive(Required(o, path, "radius"), Sub(path, "radius"));
    const double len = shape == "capsule"
                           ? NonNegative(Required(o, path, "length"), Sub(path, "length"))
                           : Positive(Required(o, path, "length"), Sub(path, "length"));
    ob.shape = shape == "capsule" ? Shape::Capsule(r, len) : Shape::Cylinder(r, len);
    ob.X_PS = placement();
  } else if (shape == "half_space") {
    CheckKeys(o, path, {"normal", "offset"}, common);
    if (Find(o, "link")) Fail(Sub(path, "link"), "a half space cannot be attached to a link");
    const std::string np = Sub(path, "normal");
    const Eigen::Vector3d n = Vec3(Required(o, path, "normal"), np);
    if (!(n.norm() > 1e-12)) Fail(np, "zero-length normal");
    const Eigen::Vector3d z = n.normalized();
    const double offset = Find(o, "offset") ? Number(*Find(o, "offset"), Sub(path, "offset")) : 0.0;
    ob.shape = Shape::HalfSpace();
    ob.X_PS.linear() =
        Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), z).toRotationMatrix();
    ob.X_PS.translation() = offset * z;
  } else if (shape == "mesh") {
    CheckKeys(o, path, {"file", "scale", "position", "pose"}, common);
    const std::string fp = Sub(path, "file");
    std::filesystem::path file(String(Required(o, path, "file"), fp));
    if (file.is_relative() && cx.options && !cx.options->base_dir.empty()) {
      file = std::filesystem::path(cx.options->base_dir) / file;
    }
    Eigen::Vector3d scale = Eigen::Vector3d::Ones();
    if (const json* sc = Find(o, "scale")) {
      const std::string sp = Sub(path, "scale");
      if (!sc->is_array() || sc->size() != 3) Fail(sp, "expected 3 numbers");
      for (int k = 0; k < 3; ++k) scale[k] = Positive((*sc)[k], Index(sp, k));
    }
    auto hull = LoadMeshHull(file.string(), scale);
    if (!hull.ok()) Fail(fp, hull.error());
    ob.shape = *hull;
    ob.X_PS = placement();
  } else {
    Fail(Sub(path, "shape"), "unknown shape " + Quote(shape) +
                                 " (known: sphere, box, capsule, cylinder, half_space, mesh)");
  }
  if (const json* l = Find(o, "link")) {
    const std::string lp = Sub(path, "link");
    const std::string name = String(*l, lp);
    const auto f = cx.skeleton.FindFrame(name);
    if (!f) Fail(lp, "unknown link " + Quote(name));
    ob.link = *f;
  }
  return ob;
}

ObjectivePtr ParseCollision(const Context& cx, const json& g, const std::string& path,
                            std::initializer_list<const char*> common) {
  CheckKeys(g, path, {"self", "margin", "smoothing", "obstacles", "ignore_pairs"}, common);
  CollisionGoalOptions opt;
  if (const json* v = Find(g, "self")) opt.self = Bool(*v, Sub(path, "self"));
  if (const json* v = Find(g, "margin")) opt.margin = NonNegative(*v, Sub(path, "margin"));
  if (const json* v = Find(g, "smoothing")) opt.smoothing = Positive(*v, Sub(path, "smoothing"));
  if (const json* obs = Find(g, "obstacles")) {
    const std::string op = Sub(path, "obstacles");
    if (!obs->is_array()) Fail(op, "expected an array of obstacles");
    for (size_t k = 0; k < obs->size(); ++k) {
      opt.obstacles.push_back(ParseObstacle(cx, (*obs)[k], Index(op, k), static_cast<int>(k)));
    }
  }
  if (const json* ip = Find(g, "ignore_pairs")) {
    const std::string pp = Sub(path, "ignore_pairs");
    if (!ip->is_array()) Fail(pp, "expected an array of [name, name] pairs");
    for (size_t k = 0; k < ip->size(); ++k) {
      const std::string kp = Index(pp, k);
      const json& pair = (*ip)[k];
      if (!pair.is_array() || pair.size() != 2) Fail(kp, "expected [name, name]");
      std::string names[2];
      for (int e = 0; e < 2; ++e) {
        names[e] = String(pair[e], Index(kp, e));
        bool known = cx.skeleton.FindFrame(names[e]).has_value();
        for (const auto& o : opt.obstacles) known |= o.name == names[e];
        if (!known) Fail(Index(kp, e), "unknown link or obstacle " + Quote(names[e]));
      }
      opt.ignore_pairs.emplace_back(names[0], names[1]);
    }
  }
  // Checked after the fields, so a file's own mistakes are reported first (and fuzzed on the
  // embedded model, which has no collision geometry).
  if (!cx.options || !cx.options->collision_model ||
      cx.options->collision_model->num_links() == 0) {
    Fail(path,
         "the model has no collision geometry (collision goals need a URDF with "
         "<collision> elements)");
  }
  return std::make_shared<CollisionGoal>(cx.skeleton, cx.options->collision_model,
                                         cx.options->allowed, std::move(opt));
}

struct GoalTypeEntry {
  const char* name;
  GoalParser parse;
};

// One line per goal type. GoalFileGoalTypes() lists these names; the conformance test checks
// that the goal registry (tests/support/goal_registry.cc) knows exactly the same set.
const GoalTypeEntry kGoalTypes[] = {
    {"aim", ParseAim},
    {"banded", ParseBanded},
    {"collision", ParseCollision},
    {"direction", ParseDirection},
    {"distance", ParseDistance},
    {"half_space", ParseHalfSpace},
    {"joint_limit_avoidance", ParseJointLimitAvoidance},
    {"line", ParseLine},
    {"orientation", ParseOrientation},
    {"plane", ParsePlane},
    {"pose", ParsePose},
    {"position", ParsePosition},
    {"posture", ParsePosture},
    {"smoothness", ParseSmoothness},
    {"support_polygon", ParseSupportPolygon},
    {"vector_pair_orientation", ParseVectorPair},
};

ObjectivePtr ParseGoalObject(const Context& cx, const json& g, const std::string& path,
                             std::initializer_list<const char*> common) {
  RequireObject(g, path);
  const std::string type = String(Required(g, path, "type"), Sub(path, "type"));
  for (const GoalTypeEntry& e : kGoalTypes) {
    if (type != e.name) continue;
    try {
      return e.parse(cx, g, path, common);
    } catch (const std::invalid_argument& ex) {
      // A goal constructor rejected a value the readers let through (e.g. a zero-length axis);
      // its message names the field ("aim.axis: zero-length vector").
      Fail(path, ex.what());
    }
  }
  std::string known;
  for (const GoalTypeEntry& e : kGoalTypes)
    known += std::string(known.empty() ? "" : ", ") + e.name;
  Fail(Sub(path, "type"), "unknown goal type " + Quote(type) + " (known: " + known + ")");
}

// ---- the file ------------------------------------------------------------------------------
void ParseBounds(const json& j, const std::string& path, const Skeleton& sk, Problem* p) {
  RequireObject(j, path);
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string bp = Sub(path, it.key());
    if (!sk.FindDof(it.key())) Fail(bp, "unknown joint " + Quote(it.key()));
    if (!it->is_array() || it->size() != 2) Fail(bp, "expected [lower, upper] (null: unbounded)");
    const double lo = NumberOrNull((*it)[0], Index(bp, 0), -kInf);
    const double hi = NumberOrNull((*it)[1], Index(bp, 1), kInf);
    if (lo > hi) Fail(bp, "lower > upper");
    p->bounds().Set(sk, it.key(), lo, hi);
  }
}

void ParseLocked(const json& j, const std::string& path, const Skeleton& sk, Problem* p) {
  RequireObject(j, path);
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string lp = Sub(path, it.key());
    if (!sk.FindDof(it.key())) Fail(lp, "unknown joint " + Quote(it.key()));
    p->bounds().Lock(sk, it.key(), Number(*it, lp));
  }
}

void ParseLinear(const json& j, const std::string& path, const Skeleton& sk, Problem* p) {
  if (!j.is_array()) Fail(path, "expected an array of constraints");
  for (size_t k = 0; k < j.size(); ++k) {
    const std::string cp = Index(path, k);
    const json& c = j[k];
    RequireObject(c, cp);
    CheckKeys(c, cp, {"name", "joints", "coefficients", "sense", "rhs", "comment"});
    const std::string name =
        Find(c, "name") ? String(c["name"], Sub(cp, "name")) : "linear#" + std::to_string(k);
    const json& js = Required(c, cp, "joints");
    const json& cs = Required(c, cp, "coefficients");
    if (!js.is_array() || js.empty())
      Fail(Sub(cp, "joints"), "expected a non-empty array of names");
    if (!cs.is_array()) Fail(Sub(cp, "coefficients"), "expected an array of numbers");
    if (cs.size() != js.size()) {
      Fail(Sub(cp, "coefficients"), std::to_string(cs.size()) + " coefficients for " +
                                        std::to_string(js.size()) + " joints");
    }
    std::vector<std::string> names;
    std::vector<double> coeffs;
    for (size_t i = 0; i < js.size(); ++i) {
      names.push_back(String(js[i], Index(Sub(cp, "joints"), i)));
      if (!sk.FindDof(names.back())) {
        Fail(Index(Sub(cp, "joints"), i), "unknown joint " + Quote(names.back()));
      }
      coeffs.push_back(Number(cs[i], Index(Sub(cp, "coefficients"), i)));
    }
    const std::string sense = Find(c, "sense") ? String(c["sense"], Sub(cp, "sense")) : "=";
    double rhs = Find(c, "rhs") ? Number(c["rhs"], Sub(cp, "rhs")) : 0.0;
    LinearConstraint::Sense s = LinearConstraint::Sense::kEqual;
    if (sense == "<=") {
      s = LinearConstraint::Sense::kLessEqual;
    } else if (sense == ">=") {  // a·θ ≥ b  ⇔  −a·θ ≤ −b
      s = LinearConstraint::Sense::kLessEqual;
      for (double& a : coeffs) a = -a;
      rhs = -rhs;
    } else if (sense != "=" && sense != "==") {
      Fail(Sub(cp, "sense"), "expected \"=\", \"<=\" or \">=\", got " + Quote(sense));
    }
    try {
      p->linear_constraints().Add(sk, name, names, coeffs, s, rhs);
    } catch (const std::invalid_argument& e) {
      Fail(cp, e.what());
    }
  }
}

void ParseSolver(const json& j, const std::string& path, GoalFile* out) {
  RequireObject(j, path);
  CheckKeys(j, path,
            {"name", "max_iterations", "max_evaluations", "max_restarts", "time_limit_s", "seed",
             "mode", "num_solutions", "position_tolerance", "rotation_tolerance", "other_tolerance",
             "constraint_tolerance", "priorities"});
  SolverOptions& o = out->options;
  constexpr long long kIntMax = std::numeric_limits<int>::max();
  if (const json* v = Find(j, "name")) {
    const std::string name = String(*v, Sub(path, "name"));
    const std::vector<std::string> names = SolverNames();
    if (std::find(names.begin(), names.end(), name) == names.end()) {
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      Fail(Sub(path, "name"), "unknown solver " + Quote(name) + " (known: " + list + ")");
    }
    out->solver = name;
  }
  if (const json* v = Find(j, "max_iterations")) {
    o.max_iterations = static_cast<int>(Integer(*v, Sub(path, "max_iterations"), 1, kIntMax));
  }
  if (const json* v = Find(j, "max_evaluations")) {
    o.max_evaluations = static_cast<int>(Integer(*v, Sub(path, "max_evaluations"), 0, kIntMax));
  }
  if (const json* v = Find(j, "max_restarts")) {
    o.max_restarts = static_cast<int>(Integer(*v, Sub(path, "max_restarts"), 0, kIntMax));
  }
  if (const json* v = Find(j, "num_solutions")) {
    o.num_solutions = static_cast<int>(Integer(*v, Sub(path, "num_solutions"), 1, kIntMax));
  }
  if (const json* v = Find(j, "seed")) {
    if (!v->is_number_integer() || (!v->is_number_unsigned() && v->get<long long>() < 0)) {
      Fail(Sub(path, "seed"), "expected an integer >= 0");
    }
    o.seed = v->get<std::uint64_t>();
  }
  if (const json* v = Find(j, "time_limit_s"))
    o.time_limit_s = NonNegative(*v, Sub(path, "time_limit_s"));
  if (const json* v = Find(j, "position_tolerance")) {
    o.position_tolerance = NonNegative(*v, Sub(path, "position_tolerance"));
  }
  if (const json* v = Find(j, "rotation_tolerance")) {
    o.rotation_tolerance = NonNegative(*v, Sub(path, "rotation_tolerance"));
  }
  if (const json* v = Find(j, "other_tolerance")) {
    o.other_tolerance = NonNegative(*v, Sub(path, "other_tolerance"));
  }
  if (const json* v = Find(j, "constraint_tolerance")) {
    o.constraint_tolerance = NonNegative(*v, Sub(path, "constraint_tolerance"));
  }
  if (const json* v = Find(j, "mode")) {
    const std::string m = String(*v, Sub(path, "mode"));
    if (m == "speed") {
      o.mode = SolveMode::kSpeed;
    } else if (m == "distance") {
      o.mode = SolveMode::kDistance;
    } else if (m == "best") {
      o.mode = SolveMode::kBest;
    } else {
      Fail(Sub(path, "mode"), "expected \"speed\", \"distance\" or \"best\", got " + Quote(m));
    }
  }
  if (const json* v = Find(j, "priorities")) {
    o.priorities = option_fields::PrioritiesField(*v, Sub(path, "priorities"));
  }
}

void ParseGoals(const json& goals, const Context& cx, Problem* p) {
  if (!goals.is_array()) Fail("goals", "expected an array of goals");
  for (size_t k = 0; k < goals.size(); ++k) {
    const std::string gp = Index("goals", k);
    const json& g = goals[k];
    ObjectivePtr obj = ParseGoalObject(cx, g, gp, kCommonKeys);
    const std::string name = Find(g, "name") ? String(g["name"], Sub(gp, "name")) : "";
    const bool hard = Find(g, "hard") ? Bool(g["hard"], Sub(gp, "hard")) : false;
    if (Find(g, "tolerance") && !hard) Fail(Sub(gp, "tolerance"), "only for hard goals");
    Term* t;
    if (hard) {
      if (Find(g, "weight")) Fail(Sub(gp, "weight"), "a hard goal has no weight");
      if (obj->is_preference()) Fail(Sub(gp, "hard"), "a preference goal cannot be hard");
      // A hard collision goal by default holds exactly d >= margin (objectives/collision_goal.h).
      const auto* collision = dynamic_cast<const CollisionGoal*>(obj.get());
      const double tol = Find(g, "tolerance")
                             ? NonNegative(g["tolerance"], Sub(gp, "tolerance"))
                             : (collision ? collision->ExactMarginTolerance() : 1e-6);
      t = &p->AddHardGoal(obj, tol, name);
    } else {
      const double w = Find(g, "weight") ? NonNegative(g["weight"], Sub(gp, "weight")) : 1.0;
      t = &p->AddGoal(obj, w, name);
    }
    if (const json* v = Find(g, "position_tolerance")) {
      t->position_tolerance = NonNegative(*v, Sub(gp, "position_tolerance"));
    }
    if (const json* v = Find(g, "rotation_tolerance")) {
      t->rotation_tolerance = NonNegative(*v, Sub(gp, "rotation_tolerance"));
    }
    if (const json* v = Find(g, "priority")) {
      if (hard) Fail(Sub(gp, "priority"), "a hard goal is a constraint of every level");
      t->priority = static_cast<int>(Integer(*v, Sub(gp, "priority"), 0, kMaxPriority));
    }
  }
}

}  // namespace

Expected<GoalFile> ParseGoalFile(const std::string& json_text, const std::string& source_name,
                                 std::shared_ptr<const Skeleton> skeleton) {
  return ParseGoalFile(json_text, source_name, std::move(skeleton), GoalFileOptions{});
}

Expected<GoalFile> ParseGoalFile(const std::string& json_text, const std::string& source_name,
                                 std::shared_ptr<const Skeleton> skeleton,
                                 const GoalFileOptions& options) {
  if (!skeleton) return Expected<GoalFile>::Error(source_name + ": no skeleton given");
  return ReadJson<GoalFile>(json_text, source_name, [&skeleton, &options](const JsonDocument& doc) {
    const json& root = doc.root();
    CheckKeys(root, "",
              {"goals", "bounds", "locked", "linear_constraints", "seed", "solver", "comment",
               "description"});
    const Skeleton& sk = *skeleton;
    GoalFile out{Problem(skeleton), SolverOptions{}, "default"};
    Problem& p = out.problem;
    // Order matters: the goals read the final bounds (joint-limit avoidance) and seed
    // (smoothness), whatever the order of the keys in the file.
    try {
      if (const json* j = Find(root, "bounds")) ParseBounds(*j, "bounds", sk, &p);
      if (const json* j = Find(root, "locked")) ParseLocked(*j, "locked", sk, &p);
    } catch (const std::invalid_argument& e) {
      Fail("bounds", e.what());
    }
    if (const json* j = Find(root, "linear_constraints")) {
      ParseLinear(*j, "linear_constraints", sk, &p);
    }
    const Context cx{sk, p, &options};
    if (const json* j = Find(root, "seed")) p.set_seed(DofVector(cx, *j, "seed", p.seed()));
    if (const json* j = Find(root, "solver")) ParseSolver(*j, "solver", &out);
    ParseGoals(Required(root, "", "goals"), cx, &p);
    return out;
  });
}

Expected<GoalFile> ReadGoalFile(const std::string& path, std::shared_ptr<const Skeleton> skeleton) {
  return ReadGoalFile(path, std::move(skeleton), GoalFileOptions{});
}

Expected<GoalFile> ReadGoalFile(const std::string& path, std::shared_ptr<const Skeleton> skeleton,
                                const GoalFileOptions& options) {
  Expected<std::string> text = ReadJsonText(path);
  if (!text.ok()) return Expected<GoalFile>::Error(text.error());
  GoalFileOptions with_dir = options;
  if (with_dir.base_dir.empty()) {
    with_dir.base_dir = std::filesystem::path(path).parent_path().string();
  }
  return ParseGoalFile(*text, path, std::move(skeleton), with_dir);
}

Expected<std::vector<CollisionObstacle>> ParseObstacleFile(const std::string& json_text,
                                                           const std::string& source_name,
                                                           std::shared_ptr<const Skeleton> skeleton,
                                                           const std::string& base_dir) {
  using R = std::vector<CollisionObstacle>;
  if (!skeleton) return Expected<R>::Error(source_name + ": no skeleton given");
  return ReadJson<R>(json_text, source_name, [&](const JsonDocument& doc) {
    const json& root = doc.root();
    RequireObject(root, "");
    CheckKeys(root, "", {"obstacles", "comment"});
    const Problem p(skeleton);
    GoalFileOptions options;
    options.base_dir = base_dir;
    const Context cx{*skeleton, p, &options};
    const json& obs = Required(root, "", "obstacles");
    if (!obs.is_array()) Fail("obstacles", "expected an array of obstacles");
    R out;
    for (size_t k = 0; k < obs.size(); ++k) {
      out.push_back(ParseObstacle(cx, obs[k], Index("obstacles", k), static_cast<int>(k)));
      for (size_t e = 0; e + 1 < out.size(); ++e) {
        if (out[e].name == out.back().name) {
          Fail(Sub(Index("obstacles", k), "name"), "duplicate obstacle name " + Quote(out[e].name));
        }
      }
    }
    return out;
  });
}

Expected<std::vector<CollisionObstacle>> ReadObstacleFile(const std::string& path,
                                                          std::shared_ptr<const Skeleton> skeleton) {
  Expected<std::string> text = ReadJsonText(path);
  if (!text.ok()) return Expected<std::vector<CollisionObstacle>>::Error(text.error());
  return ParseObstacleFile(*text, path, std::move(skeleton),
                           std::filesystem::path(path).parent_path().string());
}

std::vector<std::string> GoalFileGoalTypes() {
  std::vector<std::string> names;
  for (const GoalTypeEntry& e : kGoalTypes) names.push_back(e.name);
  std::sort(names.begin(), names.end());
  return names;
}

Expected<Eigen::VectorXd> ParseJointValues(const std::string& json_text,
                                           const std::string& source_name, const Skeleton& skeleton,
                                           const Eigen::VectorXd& base) {
  if (base.size() != skeleton.num_dofs()) {
    return Expected<Eigen::VectorXd>::Error(source_name + ": base configuration has " +
                                            std::to_string(base.size()) + " values for " +
                                            std::to_string(skeleton.num_dofs()) + " DOF");
  }
  return ReadJson<Eigen::VectorXd>(json_text, source_name, [&](const JsonDocument& doc) {
    const json& root = doc.root();
    RequireObject(root, "");
    // A pose file (the writer's format) or a bare {"name": value} object.
    const json* joints = Find(root, "joints");
    const bool pose_file = joints && joints->is_object();
    const json& values = pose_file ? *joints : root;
    const std::string path = pose_file ? "joints" : "";
    Eigen::VectorXd q = base;
    for (auto it = values.begin(); it != values.end(); ++it) {
      const std::string p = Sub(path, it.key());
      const auto i = skeleton.FindDof(it.key());
      if (!i) Fail(p, "unknown joint " + Quote(it.key()));
      q[*i] = Number(*it, p);
    }
    return q;
  });
}

Expected<Eigen::VectorXd> ReadJointValuesFile(const std::string& path, const Skeleton& skeleton,
                                              const Eigen::VectorXd& base) {
  Expected<std::string> text = ReadJsonText(path);
  if (!text.ok()) return Expected<Eigen::VectorXd>::Error(text.error());
  return ParseJointValues(*text, path, skeleton, base);
}

std::string SolvedPoseJson(const Skeleton& skeleton, const SolveResult& result,
                           const std::string& solver_name) {
  using ojson = nlohmann::ordered_json;
  auto num = [](double v) { return std::isfinite(v) ? ojson(v) : ojson(nullptr); };
  auto joints = [&](const Eigen::VectorXd& q) {
    ojson j = ojson::object();
    for (int i = 0; i < skeleton.num_dofs() && i < q.size(); ++i) {
      j[skeleton.dof_name(i)] = num(q[i]);
    }
    return j;
  };
  ojson out = ojson::object();
  out["status"] = SolveStatusName(result.status);
  out["converged"] = result.converged();
  out["message"] = result.message;
  if (!solver_name.empty()) out["solver"] = solver_name;
  out["cost"] = num(result.cost);
  out["iterations"] = result.iterations;
  out["evaluations"] = result.evaluations;
  out["restarts"] = result.restarts;
  out["time_s"] = num(result.time_s);
  out["max_constraint_violation"] = num(result.max_constraint_violation);
  out["joints"] = joints(result.q);
  ojson terms = ojson::array();
  for (const TermReport& t : result.terms) {
    ojson r = ojson::array();
    for (int i = 0; i < t.residual.size(); ++i) r.push_back(num(t.residual[i]));
    terms.push_back(ojson{{"name", t.name},
                          {"type", t.type},
                          {"weight", num(t.weight)},
                          {"hard", t.hard},
                          {"preference", t.preference},
                          {"level", t.level},
                          {"satisfied", t.satisfied},
                          {"cost", num(t.cost)},
                          {"position_error", num(t.error.position)},
                          {"rotation_error", num(t.error.rotation)},
                          {"other_error", num(t.error.other)},
                          {"residual", r}});
  }
  out["terms"] = terms;
  ojson levels = ojson::array();
  for (const LevelReport& l : result.levels) {
    levels.push_back(ojson{{"level", l.level},
                           {"cost", num(l.cost)},
                           {"has_goals", l.has_goals},
                           {"converged", l.converged},
                           {"iterations", l.iterations}});
  }
  out["levels"] = levels;
  if (result.collision) {
    const CollisionReport& c = *result.collision;
    auto vec = [&](const Eigen::Vector3d& v) { return ojson::array({num(v.x()), num(v.y()), num(v.z())}); };
    out["collision"] = ojson{{"term", c.term},
                             {"a", c.a},
                             {"b", c.b},
                             {"distance", num(c.distance)},
                             {"margin", num(c.margin)},
                             {"p_WA", vec(c.p_WA)},
                             {"p_WB", vec(c.p_WB)},
                             {"pairs", c.num_pairs}};
  }
  if (result.solutions.size() > 1) {
    ojson sols = ojson::array();
    for (const Eigen::VectorXd& q : result.solutions) sols.push_back(joints(q));
    out["solutions"] = sols;
  }
  return out.dump(2) + "\n";
}

Expected<bool> WriteSolvedPoseFile(const std::string& path, const Skeleton& skeleton,
                                   const SolveResult& result, const std::string& solver_name) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) return Expected<bool>::Error(path + ": cannot open file for writing");
  f << SolvedPoseJson(skeleton, result, solver_name);
  f.close();
  if (!f) return Expected<bool>::Error(path + ": write error");
  return true;
}

}  // namespace ikopt
