// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// ikopt.retarget: a BVH clip played on a humanoid robot (character/retarget.h), the same engine,
// map files and CSV text as `ikopt retarget` (docs/retarget.md), with the GIL released while
// the frames are solved.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "bindings.h"
#include "character/retarget.h"
#include "convert.h"
#include "io/bvh.h"
#include "io/retarget_map_file.h"
#include "io/retarget_motion_file.h"
#include "io/retarget_stats.h"
#include "io/urdf_loader.h"

namespace py = pybind11;

namespace ikopt::python {
namespace {

struct PyRetargetResult {
  RetargetResult result;
  std::string csv, stats_csv;
};

PyRetargetResult Retarget(const py::handle& bvh, const py::handle& model, const py::handle& map,
                          std::optional<int> first, std::optional<int> last,
                          const std::string& solver) {
  const std::string bvh_path = ToPath(bvh, "bvh"), model_path = ToPath(model, "model"),
                    map_path = ToPath(map, "map");
  if (!solver.empty()) CheckSolverName(solver, "solver");
  PyRetargetResult out;
  std::string error;
  {
    py::gil_scoped_release release;
    [&] {
      Expected<RetargetMap> m = ReadRetargetMapFile(map_path);
      if (!m.ok()) return void(error = "map: " + m.error());
      BvhReadOptions read;
      read.length_scale = m->bvh_scale;
      Expected<Motion> clip = ReadBvhFile(bvh_path, read);
      if (!clip.ok()) return void(error = "bvh: " + clip.error());
      UrdfOptions uo;
      uo.floating_base = true;
      Expected<Skeleton> sk = LoadUrdfFile(model_path, uo);
      if (!sk.ok()) return void(error = "model: " + sk.error());
      RetargetOptions ro;
      ro.first_frame = first;
      ro.last_frame = last;
      ro.solver = solver;
      Expected<RetargetResult> r =
          RetargetClip(clip.value(), std::make_shared<const Skeleton>(std::move(sk.value())),
                       model_path, m.value(), ro);
      if (!r.ok()) return void(error = r.error());
      out.result = std::move(r.value());
      out.csv = RobotMotionCsv(out.result);
      out.stats_csv = RetargetStatsCsv(out.result);
    }();
  }
  if (!error.empty()) throw std::invalid_argument(error);
  return out;
}

}  // namespace

void BindRetarget(py::module_& m) {
  py::class_<PyRetargetResult>(m, "RetargetResult", R"doc(
The result of ikopt.retarget: q (frames, num_dofs) robot configurations (the floating base
first: x, y, z, rz, ry, rx; then the joints, m and rad), dof_names, frames (clip frame numbers),
status and reason per frame, solve_us, iterations, the quality summary (worst_contact_slide and
worst_floor_penetration in m, worst_speed_ratio), scale, and csv / stats_csv: the exact text
`ikopt retarget --out / --stats` writes.)doc")
      .def_property_readonly("q",
                             [](const PyRetargetResult& r) {
                               const auto& q = r.result.q;
                               Eigen::MatrixXd M(static_cast<int>(q.size()),
                                                 q.empty() ? 0 : static_cast<int>(q[0].size()));
                               for (size_t t = 0; t < q.size(); ++t) {
                                 M.row(static_cast<int>(t)) = q[t].transpose();
                               }
                               return FromMatrix(M);
                             })
      .def_property_readonly("dof_names",
                             [](const PyRetargetResult& r) { return r.result.robot->dof_names(); })
      .def_property_readonly("frames",
                             [](const PyRetargetResult& r) {
                               std::vector<int> f;
                               for (const RetargetFrameStats& s : r.result.frames) {
                                 f.push_back(s.frame);
                               }
                               return f;
                             })
      .def_property_readonly("status",
                             [](const PyRetargetResult& r) {
                               std::vector<std::string> v;
                               for (const auto& s : r.result.frames) v.push_back(s.status);
                               return v;
                             })
      .def_property_readonly("reason",
                             [](const PyRetargetResult& r) {
                               std::vector<std::string> v;
                               for (const auto& s : r.result.frames) v.push_back(s.reason);
                               return v;
                             })
      .def_property_readonly("solve_us",
                             [](const PyRetargetResult& r) {
                               Eigen::VectorXd v(static_cast<int>(r.result.frames.size()));
                               for (size_t i = 0; i < r.result.frames.size(); ++i) {
                                 v[static_cast<int>(i)] = r.result.frames[i].solve_us;
                               }
                               return FromVector(v);
                             })
      .def_property_readonly("iterations",
                             [](const PyRetargetResult& r) {
                               std::vector<int> v;
                               for (const auto& s : r.result.frames) v.push_back(s.iterations);
                               return v;
                             })
      .def_property_readonly(
          "worst_contact_slide",
          [](const PyRetargetResult& r) { return r.result.worst_contact_slide(); })
      .def_property_readonly(
          "worst_floor_penetration",
          [](const PyRetargetResult& r) { return r.result.worst_floor_penetration(); })
      .def_property_readonly("worst_speed_ratio",
                             [](const PyRetargetResult& r) { return r.result.worst_speed_ratio(); })
      .def_property_readonly("scale", [](const PyRetargetResult& r) { return r.result.scale; })
      .def_readonly("csv", &PyRetargetResult::csv)
      .def_readonly("stats_csv", &PyRetargetResult::stats_csv)
      .def("__repr__", [](const PyRetargetResult& r) {
        return "<ikopt.RetargetResult " + std::to_string(r.result.q.size()) + " frames, " +
               std::to_string(r.result.num_converged()) + " converged>";
      });
  m.def("retarget", &Retarget, py::arg("bvh"), py::arg("model"), py::arg("map"),
        py::arg("first_frame") = py::none(), py::arg("last_frame") = py::none(),
        py::arg("solver") = "",
        R"doc(Plays the BVH clip on the robot (a URDF; a floating base is added above its root
link) as the retarget map file says (docs/retarget.md): the engine of `ikopt retarget`, with the
GIL released. Frames first_frame..last_frame (inclusive; default all). Returns a RetargetResult
whose csv is byte for byte what `ikopt retarget --out` writes. Raises ValueError with the one-line
message naming the file and field ("map: h1.json:3: links[1].robot: ...").)doc");
}

}  // namespace ikopt::python
