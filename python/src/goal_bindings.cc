// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// The goals of objectives/ (docs/goals.md), each constructed from a Skeleton and frame names,
// the custom PythonGoal and the gradient checker (objectives/gradient_check.h).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "bindings.h"
#include "convert.h"
#include "objectives/aim_goal.h"
#include "objectives/banded_goal.h"
#include "objectives/direction_goal.h"
#include "objectives/distance_goal.h"
#include "objectives/gradient_check.h"
#include "objectives/half_space_goal.h"
#include "objectives/joint_limit_avoidance_goal.h"
#include "objectives/line_goal.h"
#include "objectives/objective.h"
#include "objectives/orientation_goal.h"
#include "objectives/plane_goal.h"
#include "objectives/pose_goal.h"
#include "objectives/position_goal.h"
#include "objectives/posture_goal.h"
#include "objectives/smoothness_goal.h"
#include "objectives/support_polygon_goal.h"
#include "objectives/vector_pair_orientation_goal.h"
#include "python_goal.h"
#include "skeleton/kinematics.h"

namespace py = pybind11;

namespace ikopt::python {
namespace {

using ObjPtr = std::shared_ptr<Objective>;

// Optional 3-vector argument (None: zero).
Eigen::Vector3d PointOr0(const py::handle& obj, const std::string& field) {
  if (obj.is_none()) return Eigen::Vector3d::Zero();
  return ToVector3(obj, field);
}

// A full per-DOF vector from an array, or by name from a dict (missing names: `fill`).
Eigen::VectorXd PerDof(const Skeleton& sk, const py::handle& obj, const std::string& field,
                       const Eigen::VectorXd& fill) {
  if (obj.is_none()) return fill;
  if (py::isinstance<py::dict>(obj)) {
    Eigen::VectorXd v = fill;
    for (auto item : py::reinterpret_borrow<py::dict>(obj)) {
      const std::string name = py::cast<std::string>(item.first);
      const int i = sk.GetDof(name, field);
      const double x = py::cast<double>(item.second);
      if (!std::isfinite(x)) throw std::invalid_argument(field + "." + name + ": not finite");
      v[i] = x;
    }
    return v;
  }
  if (PyFloat_Check(obj.ptr()) || PyLong_Check(obj.ptr())) {
    return Eigen::VectorXd::Constant(sk.num_dofs(), py::cast<double>(obj));
  }
  return ToVector(obj, field, sk.num_dofs());
}

}  // namespace

void BindGoals(py::module_& m) {
  py::class_<Objective, ObjPtr>(m, "Objective", R"doc(
A goal: a residual r(q) in R^m with an analytic Jacobian dr/dq (m x num_dofs). Its potential is
|r|^2; a Problem minimises the weighted sum of its goals' potentials. Goals are immutable.)doc")
      .def_property_readonly("type", &Objective::type, "Type name, as in goal files.")
      .def_property_readonly("num_residuals", &Objective::num_residuals, "m.")
      .def_property_readonly("is_preference", &Objective::is_preference,
                             "Preferences (posture, smoothness, ...) are minimised but never "
                             "required for convergence.")
      .def(
          "evaluate",
          [](const Objective& o, const Skeleton& sk, const py::handle& q) {
            const Eigen::VectorXd v = ToVector(q, "q", sk.num_dofs());
            Kinematics kin(sk);
            kin.Update(v);
            Eigen::VectorXd r;
            Eigen::MatrixXd J;
            EvaluateObjective(o, kin, &r, &J);
            return py::make_tuple(FromVector(r), FromMatrix(J));
          },
          py::arg("skeleton"), py::arg("q"),
          "(r, J) at configuration q: r shape (m,), J shape (m, num_dofs).")
      .def("__repr__", [](const Objective& o) {
        return "<ikopt goal '" + o.type() + "', " + std::to_string(o.num_residuals()) +
               " residuals>";
      });

  py::class_<PositionGoal, Objective, std::shared_ptr<PositionGoal>>(m, "PositionGoal", R"doc(
A point Q on a frame F reaches a world point T: r = p_WQ(q) - p_WT (m).

PositionGoal(skeleton, frame, target, point=None): target p_WT in the world frame (m); point
p_FQ in F (m, default the origin of F).)doc")
      .def(py::init([](const Skeleton& sk, const std::string& frame, const py::handle& target,
                       const py::handle& point) {
             return std::make_shared<PositionGoal>(sk, sk.GetFrame(frame, "position.frame"),
                                                   ToVector3(target, "position.target"),
                                                   PointOr0(point, "position.point"));
           }),
           py::arg("skeleton"), py::arg("frame"), py::arg("target"), py::arg("point") = py::none());

  py::class_<OrientationGoal, Objective, std::shared_ptr<OrientationGoal>>(m, "OrientationGoal",
                                                                           R"doc(
A frame F reaches a world orientation R_WG: r = Log(R_WGᵀ R_WF(q)) (rad, axis-angle).

OrientationGoal(skeleton, frame, rotation): rotation R_WG, a 3x3 rotation matrix in the world
frame (or a 4x4 pose, whose rotation block is used).)doc")
      .def(py::init([](const Skeleton& sk, const std::string& frame, const py::handle& rotation) {
             const py::array a = ToDoubleArray(rotation, "orientation.target");
             const Eigen::Matrix3d R = a.ndim() == 2 && a.shape(0) == 4
                                           ? ToPose(a, "orientation.target").linear()
                                           : ToRotation(a, "orientation.target");
             return std::make_shared<OrientationGoal>(sk, sk.GetFrame(frame, "orientation.frame"),
                                                      R);
           }),
           py::arg("skeleton"), py::arg("frame"), py::arg("rotation"));

  py::class_<PoseGoal, Objective, std::shared_ptr<PoseGoal>>(m, "PoseGoal", R"doc(
Position and orientation of a frame F (or of an end point E fixed in F) together:
r = [p_WE(q) - p_WT (m); L * Log(R_WTᵀ R_WE(q))] with length scale L (m per rad).

PoseGoal(skeleton, frame, target, length_scale=0.2, offset=None): target X_WT, a 4x4 pose in the
world frame; offset X_FE, a 4x4 pose of E in F (default identity).)doc")
      .def(py::init([](const Skeleton& sk, const std::string& frame, const py::handle& target,
                       double length_scale, const py::handle& offset) {
             const Eigen::Isometry3d X_FE =
                 offset.is_none() ? Eigen::Isometry3d::Identity() : ToPose(offset, "pose.offset");
             return std::make_shared<PoseGoal>(sk, sk.GetFrame(frame, "pose.frame"),
                                               ToPose(target, "pose.target"), length_scale, X_FE);
           }),
           py::arg("skeleton"), py::arg("frame"), py::arg("target"), py::arg("length_scale") = 0.2,
           py::arg("offset") = py::none())
      .def_property_readonly(
          "target", [](const PoseGoal& g) { return FromPose(g.target()); }, "X_WT (4x4).")
      .def_property_readonly("length_scale", &PoseGoal::length_scale, "L, m.");

  py::class_<VectorPairOrientationGoal, Objective, std::shared_ptr<VectorPairOrientationGoal>>(
      m, "VectorPairOrientationGoal", R"doc(
Zhao & Badler's orientation goal by two vector pairs: the x and y axes of F match those of
R_WG (6 residuals, unitless). VectorPairOrientationGoal(skeleton, frame, rotation 3x3).)doc")
      .def(py::init([](const Skeleton& sk, const std::string& frame, const py::handle& rotation) {
             return std::make_shared<VectorPairOrientationGoal>(
                 sk, sk.GetFrame(frame, "vector_pair_orientation.frame"),
                 ToRotation(rotation, "vector_pair_orientation.target"));
           }),
           py::arg("skeleton"), py::arg("frame"), py::arg("rotation"));

  py::class_<AimGoal, Objective, std::shared_ptr<AimGoal>>(m, "AimGoal", R"doc(
Look-at: the axis a_F of frame F, from its origin point Q, points at a world point T.

AimGoal(skeleton, frame, axis, target, point=None): axis in F (any non-zero length), target in
the world frame (m), point Q in F (m, default the origin).)doc")
      .def(py::init([](const Skeleton& sk, const std::string& frame, const py::handle& axis,
                       const py::handle& target, const py::handle& point) {
             return std::make_shared<AimGoal>(
                 sk, sk.GetFrame(frame, "aim.frame"), ToVector3(axis, "aim.axis"),
                 ToVector3(target, "aim.target"), PointOr0(point, "aim.point"));
           }),
           py::arg("skeleton"), py::arg("frame"), py::arg("axis"), py::arg("target"),
           py::arg("point") = py::none());

  py::class_<DirectionGoal, Objective, std::shared_ptr<DirectionGoal>>(m, "DirectionGoal", R"doc(
An axis a_F of frame F keeps a world direction d_W (both normalised).
DirectionGoal(skeleton, frame, axis, direction).)doc")
      .def(py::init([](const Skeleton& sk, const std::string& frame, const py::handle& axis,
                       const py::handle& direction) {
             return std::make_shared<DirectionGoal>(sk, sk.GetFrame(frame, "direction.frame"),
                                                    ToVector3(axis, "direction.axis"),
                                                    ToVector3(direction, "direction.direction"));
           }),
           py::arg("skeleton"), py::arg("frame"), py::arg("axis"), py::arg("direction"));

  py::class_<LineGoal, Objective, std::shared_ptr<LineGoal>>(m, "LineGoal", R"doc(
A point Q of frame F stays on the world line through `origin` along `direction` (m).
LineGoal(skeleton, frame, origin, direction, point=None).)doc")
      .def(py::init([](const Skeleton& sk, const std::string& frame, const py::handle& origin,
                       const py::handle& direction, const py::handle& point) {
             return std::make_shared<LineGoal>(
                 sk, sk.GetFrame(frame, "line.frame"), ToVector3(origin, "line.origin"),
                 ToVector3(direction, "line.direction"), PointOr0(point, "line.point"));
           }),
           py::arg("skeleton"), py::arg("frame"), py::arg("origin"), py::arg("direction"),
           py::arg("point") = py::none());

  py::class_<PlaneGoal, Objective, std::shared_ptr<PlaneGoal>>(m, "PlaneGoal", R"doc(
A point Q of frame F stays on the world plane n·p = offset (n normalised; m).
PlaneGoal(skeleton, frame, normal, offset, point=None).)doc")
      .def(py::init([](const Skeleton& sk, const std::string& frame, const py::handle& normal,
                       double offset, const py::handle& point) {
             return std::make_shared<PlaneGoal>(sk, sk.GetFrame(frame, "plane.frame"),
                                                ToVector3(normal, "plane.normal"), offset,
                                                PointOr0(point, "plane.point"));
           }),
           py::arg("skeleton"), py::arg("frame"), py::arg("normal"), py::arg("offset"),
           py::arg("point") = py::none());

  py::class_<HalfSpaceGoal, Objective, std::shared_ptr<HalfSpaceGoal>>(m, "HalfSpaceGoal", R"doc(
A point Q of frame F stays where n·p <= offset (zero cost inside; m).
HalfSpaceGoal(skeleton, frame, normal, offset, point=None).)doc")
      .def(py::init([](const Skeleton& sk, const std::string& frame, const py::handle& normal,
                       double offset, const py::handle& point) {
             return std::make_shared<HalfSpaceGoal>(sk, sk.GetFrame(frame, "half_space.frame"),
                                                    ToVector3(normal, "half_space.normal"), offset,
                                                    PointOr0(point, "half_space.point"));
           }),
           py::arg("skeleton"), py::arg("frame"), py::arg("normal"), py::arg("offset"),
           py::arg("point") = py::none());

  py::class_<DistanceGoal, Objective, std::shared_ptr<DistanceGoal>>(m, "DistanceGoal", R"doc(
Two points (Q on frame A, P on frame B) at a distance within [min, max] (m).
DistanceGoal(skeleton, frame, point, other_frame, other_point, min, max=inf).)doc")
      .def(py::init([](const Skeleton& sk, const std::string& frame, const py::handle& point,
                       const std::string& other_frame, const py::handle& other_point, double dmin,
                       double dmax) {
             return std::make_shared<DistanceGoal>(
                 sk, sk.GetFrame(frame, "distance.frame"), PointOr0(point, "distance.point"),
                 sk.GetFrame(other_frame, "distance.other_frame"),
                 PointOr0(other_point, "distance.other_point"), dmin, dmax);
           }),
           py::arg("skeleton"), py::arg("frame"), py::arg("point"), py::arg("other_frame"),
           py::arg("other_point"), py::arg("min"),
           py::arg("max") = std::numeric_limits<double>::infinity());

  py::class_<BandedGoal, Objective, std::shared_ptr<BandedGoal>>(m, "BandedGoal", R"doc(
Any goal with a tolerance band: zero cost while lower <= r_inner <= upper.
BandedGoal(goal, band) (symmetric, band >= 0) or BandedGoal(goal, lower=..., upper=...).)doc")
      .def(py::init([](const ObjPtr& inner, const py::handle& band, const py::handle& lower,
                       const py::handle& upper) {
             if (!inner) throw std::invalid_argument("banded.goal: None");
             const int m = inner->num_residuals();
             if (!band.is_none()) {
               return std::make_shared<BandedGoal>(inner, ToVector(band, "banded.band", m));
             }
             return std::make_shared<BandedGoal>(inner, ToVector(lower, "banded.lower", m),
                                                 ToVector(upper, "banded.upper", m));
           }),
           py::arg("goal"), py::arg("band") = py::none(), py::arg("lower") = py::none(),
           py::arg("upper") = py::none());

  py::class_<SupportPolygonGoal, Objective, std::shared_ptr<SupportPolygonGoal>>(
      m, "SupportPolygonGoal", R"doc(
Balance: the ground projection of the centre of mass (whole tree, or the subtree of link
`root`) lies inside a convex polygon (K x 3 world points, m), optionally at a given height.
SupportPolygonGoal(skeleton, polygon, root=None, up=(0, 0, 1), height=None).)doc")
      .def(py::init([](const Skeleton& sk, const py::handle& polygon,
                       const std::optional<std::string>& root, const py::handle& up,
                       std::optional<double> height) {
             const Eigen::MatrixXd P = ToMatrix(polygon, "support_polygon.polygon", -1, 3);
             std::vector<Eigen::Vector3d> pts;
             for (Eigen::Index i = 0; i < P.rows(); ++i) pts.push_back(P.row(i).transpose());
             std::optional<FrameId> r;
             if (root) r = sk.GetFrame(*root, "support_polygon.root");
             const Eigen::Vector3d u =
                 up.is_none() ? Eigen::Vector3d::UnitZ() : ToVector3(up, "support_polygon.up");
             return std::make_shared<SupportPolygonGoal>(sk, pts, r, u, height);
           }),
           py::arg("skeleton"), py::arg("polygon"), py::arg("root") = py::none(),
           py::arg("up") = py::none(), py::arg("height") = py::none());

  py::class_<PostureGoal, Objective, std::shared_ptr<PostureGoal>>(m, "PostureGoal", R"doc(
Preference toward a rest pose: r_i = sqrt(k_i) (q_i - rest_i) (rad or m).

PostureGoal(skeleton, rest=None, stiffness=None): rest and stiffness are full vectors
(num_dofs), or dicts by DOF name (missing DOF: mid-limit rest, stiffness 1), or (stiffness) one
number for every DOF. A stiffness of 0 leaves a DOF free.)doc")
      .def(py::init([](const Skeleton& sk, const py::handle& rest, const py::handle& stiffness) {
             const Eigen::VectorXd r = PerDof(sk, rest, "posture.rest", sk.MidConfiguration());
             const Eigen::VectorXd k =
                 PerDof(sk, stiffness, "posture.stiffness", Eigen::VectorXd::Ones(sk.num_dofs()));
             return std::make_shared<PostureGoal>(sk, r, k);
           }),
           py::arg("skeleton"), py::arg("rest") = py::none(), py::arg("stiffness") = py::none());

  py::class_<SmoothnessGoal, Objective, std::shared_ptr<SmoothnessGoal>>(m, "SmoothnessGoal",
                                                                         R"doc(
Preference toward a previous configuration: r_i = sqrt(k_i) (q_i - previous_i).
SmoothnessGoal(skeleton, previous, stiffness=1.0) (stiffness: a number, a vector or a dict).)doc")
      .def(
          py::init([](const Skeleton& sk, const py::handle& previous, const py::handle& stiffness) {
            return std::make_shared<SmoothnessGoal>(
                sk, ToVector(previous, "smoothness.previous", sk.num_dofs()),
                PerDof(sk, stiffness, "smoothness.stiffness",
                       Eigen::VectorXd::Ones(sk.num_dofs())));
          }),
          py::arg("skeleton"), py::arg("previous"), py::arg("stiffness") = 1.0);

  py::class_<JointLimitAvoidanceGoal, Objective, std::shared_ptr<JointLimitAvoidanceGoal>>(
      m, "JointLimitAvoidanceGoal", R"doc(
Preference away from the joint limits: zero inside the middle of the range, growing in the
outer `margin` fraction of each range. JointLimitAvoidanceGoal(skeleton, margin=0.1,
stiffness=1.0, joints=[]) (joints: DOF names; empty: every DOF with finite limits).)doc")
      .def(py::init([](const Skeleton& sk, double margin, double stiffness,
                       const std::vector<std::string>& joints) {
             return std::make_shared<JointLimitAvoidanceGoal>(sk, margin, stiffness, joints);
           }),
           py::arg("skeleton"), py::arg("margin") = 0.1, py::arg("stiffness") = 1.0,
           py::arg("joints") = std::vector<std::string>{});

  py::class_<PythonGoal, Objective, std::shared_ptr<PythonGoal>>(m, "PythonGoal", R"doc(
A custom goal written in Python: residual(q) -> (m,) and jacobian(q) -> (m, num_dofs), numpy
callables of the full configuration q (rad or m).

PythonGoal(skeleton, num_residuals, residual, jacobian, preference=False, name="python")

Slower than a built-in goal: every evaluation calls back into Python holding the GIL (a batch
of problems with Python goals runs one evaluation at a time). Check the Jacobian with
ikopt.check_jacobian before solving. If a callable raises or returns a wrong shape or a NaN,
the solve stops and ikopt.solve raises RuntimeError with that error. A non-preference goal
counts as met when |r| <= SolverOptions.other_tolerance.)doc")
      .def(py::init([](const Skeleton& sk, int m, py::object residual, py::object jacobian,
                       bool preference, const std::string& name) {
             return std::make_shared<PythonGoal>(sk.num_dofs(), m, std::move(residual),
                                                 std::move(jacobian), preference, name);
           }),
           py::arg("skeleton"), py::arg("num_residuals"), py::arg("residual"), py::arg("jacobian"),
           py::arg("preference") = false, py::arg("name") = "python")
      .def_property_readonly("name", &PythonGoal::name);

  py::class_<GradientCheckResult>(
      m, "GradientCheckResult", "The result of ikopt.check_jacobian (objectives/gradient_check.h).")
      .def_readonly("max_relative_error", &GradientCheckResult::max_relative_error,
                    "max |J - J_fd| / max(1, max |J_fd|) over the columns that are not kinked.")
      .def_readonly("worst_row", &GradientCheckResult::worst_row)
      .def_readonly("worst_col", &GradientCheckResult::worst_col)
      .def_readonly("kinked_columns", &GradientCheckResult::kinked_columns)
      .def_property_readonly("residual",
                             [](const GradientCheckResult& r) { return FromVector(r.residual); })
      .def_property_readonly("analytic",
                             [](const GradientCheckResult& r) { return FromMatrix(r.analytic); })
      .def_property_readonly("numeric",
                             [](const GradientCheckResult& r) { return FromMatrix(r.numeric); })
      .def_readonly("problem", &GradientCheckResult::problem,
                    "Empty if the structural checks passed, else what failed.")
      .def("ok", &GradientCheckResult::ok, py::arg("tolerance") = 1e-6,
           "True if the structural checks passed and max_relative_error <= tolerance.")
      .def("__repr__", [](const GradientCheckResult& r) {
        return "<GradientCheckResult max_relative_error=" + std::to_string(r.max_relative_error) +
               (r.problem.empty() ? "" : " problem='" + r.problem + "'") + ">";
      });

  m.def(
      "check_jacobian",
      [](const ObjPtr& goal, const Skeleton& sk, const py::handle& q, double step,
         double kink_threshold) {
        if (!goal) throw std::invalid_argument("goal: None");
        const Eigen::VectorXd v = ToVector(q, "q", sk.num_dofs());
        GradientCheckOptions o;
        o.step = step;
        o.kink_threshold = kink_threshold;
        GradientCheckResult r = CheckObjectiveJacobian(*goal, sk, v, o);
        if (auto* pg = dynamic_cast<const PythonGoal*>(goal.get())) {
          const std::string e = pg->TakeError();
          if (!e.empty()) throw std::runtime_error(e);
        }
        return r;
      },
      py::arg("goal"), py::arg("skeleton"), py::arg("q"), py::arg("step") = 1e-6,
      py::arg("kink_threshold") = 1e-3,
      "The project's gradient checker: the goal's analytic Jacobian at q against central "
      "finite differences of its residual (step in rad or m), plus structural checks. Works "
      "the same for built-in goals and PythonGoal.");
}

}  // namespace ikopt::python
