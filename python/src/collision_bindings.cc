// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Collision avoidance (docs/collision.md): a URDF's collision geometry and allowed pairs
// (io/collision_loader.h), obstacles (the goal file's "obstacles" shapes) and the collision goal
// (objectives/collision_goal.h).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bindings.h"
#include "collision/mesh_hull.h"
#include "convert.h"
#include "io/collision_loader.h"
#include "objectives/collision_goal.h"
#include "skeleton/kinematics.h"

namespace py = pybind11;

namespace ikopt::python {
namespace {

using NamePairs = std::vector<std::pair<std::string, std::string>>;

// ikopt.CollisionObstacle: an obstacle whose link is still a name (resolved against the
// skeleton of the goal it joins).
struct ObstacleSpec {
  CollisionObstacle obstacle;
  std::string link;  // empty: fixed in the world
};

// The placement of an obstacle: a 4x4 pose, or a position (not both), else the identity.
Eigen::Isometry3d Placement(const py::handle& pose, const py::handle& position,
                            const std::string& field) {
  if (!pose.is_none() && !position.is_none()) {
    throw std::invalid_argument(field + ": give position or pose, not both");
  }
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (!pose.is_none()) X = ToPose(pose, field + ".pose");
  if (!position.is_none()) X.translation() = ToVector3(position, field + ".position");
  return X;
}

ObstacleSpec Placed(const std::string& name, Shape shape, const py::handle& pose,
                    const py::handle& position, const std::optional<std::string>& link,
                    const std::string& field) {
  ObstacleSpec o;
  o.obstacle.name = name;
  o.obstacle.shape = std::move(shape);
  o.obstacle.X_PS = Placement(pose, position, field);
  if (link) o.link = *link;
  return o;
}

}  // namespace

void BindCollision(py::module_& m) {
  py::class_<CollisionSetup, std::shared_ptr<CollisionSetup>>(m, "CollisionSetup", R"doc(
A model's collision geometry (shapes per link, meshes as convex hulls, in the link frames) and
its allowed-collision matrix (the self pairs not checked, each with its reason), as
load_collision reads them. Immutable; shared by the goals made from it.)doc")
      .def_property_readonly(
          "link_names",
          [](const CollisionSetup& s) {
            std::vector<std::string> names;
            for (const LinkGeometry& l : s.model->links()) names.push_back(l.link);
            return names;
          },
          "links with geometry, in the model's order")
      .def_property_readonly("num_shapes",
                             [](const CollisionSetup& s) {
                               int n = 0;
                               for (const LinkGeometry& l : s.model->links())
                                 n += static_cast<int>(l.shapes.size());
                               return n;
                             })
      .def_property_readonly(
          "disabled_pairs",
          [](const CollisionSetup& s) {
            std::vector<std::tuple<std::string, std::string, std::string>> out;
            for (const DisabledPair& d : s.allowed.disabled()) {
              out.emplace_back(s.model->link(d.a).link, s.model->link(d.b).link,
                               DisableReasonName(d.reason));
            }
            return out;
          },
          "[(link_a, link_b, reason)]: self pairs not checked (reasons: rigid, adjacent, default, "
          "never, always, srdf, user)")
      .def_property_readonly(
          "checked_pairs",
          [](const CollisionSetup& s) {
            std::vector<std::pair<std::string, std::string>> out;
            for (const auto& [a, b] : s.allowed.CheckedPairs()) {
              out.emplace_back(s.model->link(a).link, s.model->link(b).link);
            }
            return out;
          },
          "[(link_a, link_b)]: the self pairs a collision goal checks")
      .def_readonly("warnings", &CollisionSetup::warnings,
                    "one line per mesh left out (ignore_missing_meshes)");

  m.def(
      "load_collision",
      [](const py::handle& path, const Skeleton& sk, const std::vector<std::string>& package_paths,
         const py::handle& srdf, const NamePairs& ignore_pairs, bool ignore_missing_meshes,
         bool keep_default_pairs) {
        CollisionLoadOptions o;
        o.package_paths = package_paths;
        o.ignore_missing_meshes = ignore_missing_meshes;
        o.pairs.default_pose = !keep_default_pairs;
        if (!srdf.is_none()) o.srdf_path = ToPath(srdf, "srdf");
        o.ignore_pairs = ignore_pairs;
        Expected<CollisionSetup> s = LoadUrdfCollision(ToPath(path, "path"), sk, o);
        if (!s.ok()) throw std::invalid_argument(s.error());
        return std::make_shared<CollisionSetup>(std::move(s).value());
      },
      py::arg("path"), py::arg("skeleton"), py::arg("package_paths") = std::vector<std::string>{},
      py::arg("srdf") = py::none(), py::arg("ignore_pairs") = NamePairs{},
      py::arg("ignore_missing_meshes") = false, py::arg("keep_default_pairs") = false,
      R"doc(Reads the <collision> elements of URDF file `path` for `skeleton` (loaded from the same
file): what `ikopt check` and a goal file's "collision" goal use. package_paths: folders for
package:// meshes (then IKOPT_PACKAGE_PATH, then the URDF's folder); srdf: a file whose
<disable_collisions> pairs are not checked; ignore_pairs: [(link, link)] not checked;
keep_default_pairs: also check the pairs in collision at the default pose (0, or mid-limits where
0 is outside the limits), which are otherwise disabled as "default" (ikopt check
--keep-default-pairs). A model
without <collision> elements gives an empty setup. Raises ValueError with the loader's one-line
message (a missing mesh names the link and every path tried).)doc");

  py::class_<ObstacleSpec>(m, "CollisionObstacle", R"doc(
An obstacle for CollisionGoal, fixed in the world or attached to a link (its pose then in the
link's frame), m. Made by the static methods sphere, box, capsule, cylinder, half_space and
mesh, which take the goal file's keys (docs/goals.md#collision).)doc")
      .def_property_readonly("name", [](const ObstacleSpec& o) { return o.obstacle.name; })
      .def_property_readonly(
          "pose", [](const ObstacleSpec& o) { return FromPose(o.obstacle.X_PS); },
          "X_PS: the shape frame in the world, or in the link's frame")
      .def_property_readonly("link",
                             [](const ObstacleSpec& o) -> std::optional<std::string> {
                               if (o.link.empty()) return std::nullopt;
                               return o.link;
                             })
      .def_static(
          "sphere",
          [](double radius, const py::handle& position, const py::handle& pose,
             const std::string& name, std::optional<std::string> link) {
            return Placed(name, Shape::Sphere(radius), pose, position, link, "obstacle");
          },
          py::arg("radius"), py::arg("position") = py::none(), py::arg("pose") = py::none(),
          py::arg("name") = "obstacle", py::arg("link") = py::none(),
          "A ball of `radius` (m) centred at `position` (or the origin of `pose`).")
      .def_static(
          "box",
          [](const py::handle& size, const py::handle& position, const py::handle& pose,
             const std::string& name, std::optional<std::string> link) {
            return Placed(name, Shape::Box(ToVector3(size, "obstacle.size")), pose, position, link,
                          "obstacle");
          },
          py::arg("size"), py::arg("position") = py::none(), py::arg("pose") = py::none(),
          py::arg("name") = "obstacle", py::arg("link") = py::none(),
          "A box of full edge lengths `size` [x, y, z] (m), centred on its frame.")
      .def_static(
          "capsule",
          [](double radius, double length, const py::handle& position, const py::handle& pose,
             const std::string& name, std::optional<std::string> link) {
            return Placed(name, Shape::Capsule(radius, length), pose, position, link, "obstacle");
          },
          py::arg("radius"), py::arg("length"), py::arg("position") = py::none(),
          py::arg("pose") = py::none(), py::arg("name") = "obstacle", py::arg("link") = py::none(),
          "A segment of `length` along z of its frame, centred, swept by `radius` (m).")
      .def_static(
          "cylinder",
          [](double radius, double length, const py::handle& position, const py::handle& pose,
             const std::string& name, std::optional<std::string> link) {
            return Placed(name, Shape::Cylinder(radius, length), pose, position, link, "obstacle");
          },
          py::arg("radius"), py::arg("length"), py::arg("position") = py::none(),
          py::arg("pose") = py::none(), py::arg("name") = "obstacle", py::arg("link") = py::none(),
          "A cylinder of `radius` and full `length` (m) along z of its frame, centred.")
      .def_static(
          "half_space",
          [](const py::handle& normal, double offset, const std::string& name) {
            const Eigen::Vector3d n = ToVector3(normal, "obstacle.normal");
            if (!(n.norm() > 1e-12)) throw std::invalid_argument("obstacle.normal: zero length");
            if (!std::isfinite(offset)) throw std::invalid_argument("obstacle.offset: not finite");
            // As the goal-file reader places it: the shape's z ≤ 0 turned onto n̂, moved by offset.
            const Eigen::Vector3d z = n.normalized();
            ObstacleSpec o;
            o.obstacle.name = name;
            o.obstacle.shape = Shape::HalfSpace();
            o.obstacle.X_PS.linear() =
                Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), z).toRotationMatrix();
            o.obstacle.X_PS.translation() = offset * z;
            return o;
          },
          py::arg("normal"), py::arg("offset") = 0.0, py::arg("name") = "obstacle",
          "The solid {x : n̂·x <= offset} (n̂ = normal/|normal|, m), in the world only.")
      .def_static(
          "mesh",
          [](const py::handle& file, const py::handle& scale, const py::handle& position,
             const py::handle& pose, const std::string& name, std::optional<std::string> link) {
            const Eigen::Vector3d s =
                scale.is_none() ? Eigen::Vector3d::Ones() : ToVector3(scale, "obstacle.scale");
            Expected<Shape> hull = LoadMeshHull(ToPath(file, "obstacle.file"), s);
            if (!hull.ok()) throw std::invalid_argument("obstacle.file: " + hull.error());
            return Placed(name, std::move(hull).value(), pose, position, link, "obstacle");
          },
          py::arg("file"), py::arg("scale") = py::none(), py::arg("position") = py::none(),
          py::arg("pose") = py::none(), py::arg("name") = "obstacle", py::arg("link") = py::none(),
          "The convex hull of a mesh file (STL, OBJ, DAE, ...; scale per axis).");

  py::class_<CollisionGoal, Objective, std::shared_ptr<CollisionGoal>>(m, "CollisionGoal", R"doc(
Links clear of each other (self pairs the setup leaves checked) and of obstacles by `margin` (m):
one residual per pair, r = h(margin - d) with d the signed distance (m) and h a C1 hinge of band
`smoothing` (m): 0 once d >= margin + smoothing, the margin's violation once d <= margin -
smoothing (docs/collision.md). The goal file's "collision" goal.

CollisionGoal(skeleton, collision, margin=0.01, smoothing=0.005, self=True, obstacles=[],
              ignore_pairs=[]); collision: a CollisionSetup (load_collision) of this skeleton;
ignore_pairs: [(name, name)] of links or obstacles not to check.)doc")
      .def(py::init([](const Skeleton& sk, const std::shared_ptr<CollisionSetup>& setup,
                       double margin, double smoothing, bool self,
                       const std::vector<ObstacleSpec>& obstacles, const NamePairs& ignore_pairs) {
             if (!setup) throw std::invalid_argument("collision: None");
             CollisionGoalOptions o;
             o.margin = margin;
             o.smoothing = smoothing;
             o.self = self;
             o.ignore_pairs = ignore_pairs;
             for (size_t k = 0; k < obstacles.size(); ++k) {
               CollisionObstacle ob = obstacles[k].obstacle;
               if (!obstacles[k].link.empty()) {
                 ob.link =
                     sk.GetFrame(obstacles[k].link, "obstacles[" + std::to_string(k) + "].link");
               }
               o.obstacles.push_back(std::move(ob));
             }
             return std::make_shared<CollisionGoal>(sk, setup->model, setup->allowed, std::move(o));
           }),
           py::arg("skeleton"), py::arg("collision"), py::arg("margin") = 0.01,
           py::arg("smoothing") = 0.005, py::arg("self") = true,
           py::arg("obstacles") = std::vector<ObstacleSpec>{},
           py::arg("ignore_pairs") = NamePairs{})
      .def_property_readonly(
          "pair_names",
          [](const CollisionGoal& g) {
            std::vector<std::string> names;
            for (int i = 0; i < g.num_residuals(); ++i) names.push_back(g.PairName(i));
            return names;
          },
          "'link_a / link_b' or 'link / obstacle', one per residual")
      .def(
          "distances",
          [](const CollisionGoal& g, const Skeleton& sk, const py::handle& q) {
            Kinematics kin(sk);
            kin.Update(ToVector(q, "q", sk.num_dofs()));
            Eigen::VectorXd d(g.num_residuals());
            for (int i = 0; i < g.num_residuals(); ++i) d[i] = g.PairDistance(kin, i).distance;
            return FromVector(d);
          },
          py::arg("skeleton"), py::arg("q"),
          "Signed distance of every pair at q (m, negative: penetration), pair_names' order.")
      .def(
          "closest",
          [](const CollisionGoal& g, const Skeleton& sk, const py::handle& q) {
            Kinematics kin(sk);
            kin.Update(ToVector(q, "q", sk.num_dofs()));
            const CollisionSummary s = g.Closest(kin);
            return py::make_tuple(s.a, s.b, s.distance);
          },
          py::arg("skeleton"), py::arg("q"),
          "(name_a, name_b, distance): the closest checked pair at q (m).");
}

}  // namespace ikopt::python
