// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// ikopt.Skeleton: the immutable tree (skeleton/skeleton.h) and forward kinematics
// (skeleton/kinematics.h), with configurations as numpy vectors of num_dofs values.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <stdexcept>
#include <string>

#include "bindings.h"
#include "convert.h"
#include "io/urdf_loader.h"
#include "skeleton/kinematics.h"
#include "skeleton/skeleton.h"

namespace py = pybind11;

namespace ikopt::python {
namespace {

using SkeletonPtr = std::shared_ptr<Skeleton>;

SkeletonPtr FromExpected(Expected<Skeleton>&& e) {
  if (!e.ok()) throw std::invalid_argument(e.error());
  return std::make_shared<Skeleton>(std::move(e).value());
}

Kinematics Fk(const Skeleton& sk, const py::handle& q) {
  const Eigen::VectorXd v = ToVector(q, "q", sk.num_dofs());
  Kinematics kin(sk);
  kin.Update(v);
  return kin;
}

py::list Names(const std::vector<std::string>& names) {
  py::list l;
  for (const std::string& n : names) l.append(n);
  return l;
}

}  // namespace

void BindSkeleton(py::module_& m) {
  py::class_<Skeleton, SkeletonPtr>(m, "Skeleton", R"doc(
An immutable kinematic tree of links and joints (skeleton/skeleton.h).

A configuration q is a float64 vector of num_dofs values: radians for rotations, metres for
translations, in the order of dof_names. Poses are 4x4 homogeneous matrices of a frame in the
world frame (the root link's frame). Make one with Skeleton.from_urdf, Skeleton.from_urdf_string
or Skeleton.default(). A Skeleton is read-only and may be shared by threads and problems.)doc")
      .def_static(
          "from_urdf",
          [](const py::handle& path, bool floating_base) {
            UrdfOptions o;
            o.floating_base = floating_base;
            return FromExpected(LoadUrdfFile(ToPath(path, "path"), o));
          },
          py::arg("path"), py::arg("floating_base") = false,
          "Loads a URDF file. floating_base=True puts a 6-DOF floating joint (x, y, z, rz, ry, "
          "rx; unbounded) above the URDF root (humanoids). Raises ValueError with the loader's "
          "one-line message (file, joint or link at fault).")
      .def_static(
          "from_urdf_string",
          [](const std::string& xml, const std::string& source_name, bool floating_base) {
            UrdfOptions o;
            o.floating_base = floating_base;
            return FromExpected(LoadUrdfString(xml, source_name, o));
          },
          py::arg("xml"), py::arg("source_name") = "<string>", py::arg("floating_base") = false,
          "Loads URDF text; source_name stands for the file name in error messages.")
      .def_static(
          "default",
          [](bool floating_base) {
            UrdfOptions o;
            o.floating_base = floating_base;
            return std::make_shared<Skeleton>(LoadDefaultModel(o));
          },
          py::arg("floating_base") = false,
          "The embedded default model (Franka Panda, 8 DOF: 7 arm joints and the finger joint; "
          "the second finger mimics the first).")
      .def_property_readonly("name", &Skeleton::name, "The model's name (URDF robot name).")
      .def_property_readonly("num_dofs", &Skeleton::num_dofs, "Number of DOF (size of q).")
      .def_property_readonly(
          "dof_names", [](const Skeleton& s) { return Names(s.dof_names()); },
          "DOF names in q order (a single-DOF joint's DOF is named after the joint).")
      .def_property_readonly(
          "lower", [](const Skeleton& s) { return FromVector(s.lower_limits()); },
          "Lower joint limits (rad or m; -inf where unbounded), shape (num_dofs,).")
      .def_property_readonly(
          "upper", [](const Skeleton& s) { return FromVector(s.upper_limits()); },
          "Upper joint limits (rad or m; +inf where unbounded), shape (num_dofs,).")
      .def_property_readonly(
          "frame_names",
          [](const Skeleton& s) {
            py::list l;
            for (int i = 0; i < s.num_frames(); ++i) l.append(s.frame(FrameId{i}).name);
            return l;
          },
          "Every frame: the links, then user frames.")
      .def_property_readonly(
          "joint_names",
          [](const Skeleton& s) {
            py::list l;
            for (int i = 0; i < s.num_joints(); ++i) l.append(s.joint(JointId{i}).name);
            return l;
          },
          "Every joint, fixed ones included.")
      .def_property_readonly(
          "leaf_frames",
          [](const Skeleton& s) {
            py::list l;
            for (FrameId f : s.LeafFrames()) l.append(s.frame(f).name);
            return l;
          },
          "End-effector candidates: links without a child link, and user frames.")
      .def_property_readonly(
          "dof_is_translation",
          [](const Skeleton& s) {
            py::list l;
            for (int i = 0; i < s.num_dofs(); ++i) l.append(s.dof_is_translation(i));
            return l;
          },
          "Per DOF: True for a translation (m), False for a rotation (rad).")
      .def_property_readonly("total_mass", &Skeleton::TotalMass, "Mass of the whole tree, kg.")
      .def(
          "mid_configuration", [](const Skeleton& s) { return FromVector(s.MidConfiguration()); },
          "The mid-point of the limits (0 for a DOF with an infinite bound).")
      .def(
          "zero_configuration", [](const Skeleton& s) { return FromVector(s.ZeroConfiguration()); },
          "The zero configuration.")
      .def(
          "dof_index", [](const Skeleton& s, const std::string& name) { return s.GetDof(name); },
          py::arg("name"),
          "Index in q of a DOF (or single-DOF joint) by name; ValueError if unknown.")
      .def(
          "dofs_between",
          [](const Skeleton& s, const std::string& base, const std::string& tip) {
            return s.DofsBetween(s.GetFrame(base, "base"), s.GetFrame(tip, "tip"));
          },
          py::arg("base"), py::arg("tip"),
          "Indices of the DOF that move frame tip relative to frame base, ascending. ValueError "
          "if base is not an ancestor of tip.")
      .def(
          "frame_pose",
          [](const Skeleton& s, const py::handle& q, const std::string& frame) {
            const FrameId f = s.GetFrame(frame, "frame");
            return FromPose(Fk(s, q).FramePose(f));
          },
          py::arg("q"), py::arg("frame"),
          "Pose X_WF (4x4) of a frame in the world frame at configuration q.")
      .def(
          "fk",
          [](const Skeleton& s, const py::handle& q) {
            const Kinematics kin = Fk(s, q);
            py::dict d;
            for (int i = 0; i < s.num_frames(); ++i) {
              d[py::str(s.frame(FrameId{i}).name)] = FromPose(kin.FramePose(FrameId{i}));
            }
            return d;
          },
          py::arg("q"), "Forward kinematics: {frame name: 4x4 pose in the world frame}.")
      .def(
          "frame_jacobian",
          [](const Skeleton& s, const py::handle& q, const std::string& frame) {
            const FrameId f = s.GetFrame(frame, "frame");
            Eigen::MatrixXd J;
            Fk(s, q).FrameJacobian(f, &J);
            return FromMatrix(J);
          },
          py::arg("q"), py::arg("frame"),
          "6 x num_dofs Jacobian of a frame at q: rows [v; w], the linear velocity of its origin "
          "and its angular velocity, world-aligned.")
      .def(
          "center_of_mass",
          [](const Skeleton& s, const py::handle& q) {
            return FromVector(Fk(s, q).CenterOfMass());
          },
          py::arg("q"), "Centre of mass of the whole tree in the world frame, m.")
      .def("__repr__", [](const Skeleton& s) {
        return "<ikopt.Skeleton '" + s.name() + "': " + std::to_string(s.num_dofs()) + " DOF, " +
               std::to_string(s.num_frames()) + " frames>";
      });
}

}  // namespace ikopt::python
