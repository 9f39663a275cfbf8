// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// BVH clips (io/bvh.h) as a Skeleton (character/figure.h: the root floating, every joint its
// Euler channels) and the per-frame configurations of that skeleton.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <stdexcept>
#include <string>

#include "bindings.h"
#include "character/figure.h"
#include "character/motion.h"
#include "convert.h"
#include "io/bvh.h"

namespace py = pybind11;

namespace ikopt::python {
namespace {

// A loaded clip: its skeleton and every frame as a configuration of it.
struct PyMotion {
  std::shared_ptr<Skeleton> skeleton;
  Eigen::MatrixXd frames;  // num_frames x num_dofs
  double frame_time = 0.0;
  std::vector<std::string> joint_names;
};

BvhReadOptions ReadOptions(double length_scale) {
  BvhReadOptions o;
  o.length_scale = length_scale;
  return o;
}

PyMotion LoadMotion(const py::handle& path, double length_scale) {
  Expected<Motion> clip = ReadBvhFile(ToPath(path, "path"), ReadOptions(length_scale));
  if (!clip.ok()) throw std::invalid_argument(clip.error());
  const Motion& m = clip.value();
  FigureSkeleton fig = MakeFigureSkeleton(m);
  PyMotion out;
  out.skeleton = std::const_pointer_cast<Skeleton>(fig.skeleton);
  out.frames.resize(m.num_frames(), fig.skeleton->num_dofs());
  for (int f = 0; f < m.num_frames(); ++f) out.frames.row(f) = fig.FrameConfiguration(m, f);
  out.frame_time = m.frame_time;
  for (const MotionJoint& j : m.joints) out.joint_names.push_back(j.name);
  return out;
}

}  // namespace

void BindBvh(py::module_& m) {
  py::class_<PyMotion>(m, "Motion", R"doc(
A BVH clip read by ikopt.load_bvh: skeleton (the clip's hierarchy as a Skeleton, root floating
below a fixed 'world' link, each joint its channels; end sites are frames '<joint>_end'),
frames (num_frames, num_dofs) configurations of that skeleton (m, rad), frame_time (s) and
joint_names (the clip's joints).)doc")
      .def_readonly("skeleton", &PyMotion::skeleton)
      .def_property_readonly("frames", [](const PyMotion& p) { return FromMatrix(p.frames); })
      .def_readonly("frame_time", &PyMotion::frame_time)
      .def_readonly("joint_names", &PyMotion::joint_names)
      .def_property_readonly("num_frames", [](const PyMotion& p) { return p.frames.rows(); })
      .def("__repr__", [](const PyMotion& p) {
        return "<ikopt.Motion " + std::to_string(p.frames.rows()) + " frames, " +
               std::to_string(p.skeleton->num_dofs()) + " DOF>";
      });
  m.def("load_bvh", &LoadMotion, py::arg("path"), py::arg("length_scale") = 1.0,
        R"doc(Reads a BVH clip (lengths times length_scale, in metres per file unit: 1 for files
in metres, ikopt.CMU_LENGTH_SCALE for the CMU database) into a Motion. Raises ValueError with the
reader's one-line message ("<path>:<line>: <what>").)doc");
  m.attr("CMU_LENGTH_SCALE") = kCmuLengthScale;
  m.def(
      "_skeleton_from_bvh",
      [](const py::handle& path, double length_scale) {
        return LoadMotion(path, length_scale).skeleton;
      },
      py::arg("path"), py::arg("length_scale") = 1.0);
}

}  // namespace ikopt::python
