// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// ikopt.ChainIK: tracikpy-like chain IK (chain_ik.h), one pose or a batch (without the GIL).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include "bindings.h"
#include "chain_ik.h"
#include "convert.h"
#include "io/urdf_loader.h"
#include "solver/solver.h"

namespace py = pybind11;

namespace ikopt::python {
namespace {

struct ChainBatch {
  py::array_t<double> q, position_error, rotation_error, time_s;
  py::array_t<bool> converged;
  py::array_t<int> iterations, restarts;
  std::vector<SolveStatus> status;  // names made when asked for
  double wall_time_s = 0.0;
};

std::shared_ptr<const Skeleton> ModelOf(const py::handle& model, bool floating_base) {
  if (py::isinstance<Skeleton>(model)) return model.cast<std::shared_ptr<Skeleton>>();
  if (py::isinstance<py::str>(model) || py::hasattr(model, "__fspath__")) {
    const std::string path = ToPath(model, "model");
    UrdfOptions o;
    o.floating_base = floating_base;
    Expected<Skeleton> sk = LoadUrdfFile(path, o);
    if (!sk.ok()) throw std::invalid_argument(sk.error());
    return std::make_shared<const Skeleton>(std::move(sk).value());
  }
  throw std::invalid_argument("model: expected a URDF path or an ikopt.Skeleton");
}

std::optional<Eigen::VectorXd> SeedOf(const ChainIk& ik, const py::handle& seed,
                                      const std::string& field) {
  if (seed.is_none()) return std::nullopt;
  return ToVector(seed, field, static_cast<int>(ik.dofs().size()));
}

}  // namespace

void BindChainIk(py::module_& m) {
  py::class_<ChainSolve>(m, "ChainSolveResult", R"doc(
One ChainIK solve: q (chain values, chain order, rad or m), status, converged, position_error
(m) and rotation_error (rad) of the tip in the base frame as ikopt bench measures them, the
solver's iterations, restarts and time_s, and result (the full SolveResult).)doc")
      .def_property_readonly("q", [](const ChainSolve& s) { return FromVector(s.q_chain); })
      .def_property_readonly(
          "q_full", [](const ChainSolve& s) { return FromVector(s.result.q); },
          "the full configuration (DOF outside the chain at mid-limits)")
      .def_property_readonly(
          "status",
          [](const ChainSolve& s) { return std::string(SolveStatusName(s.result.status)); })
      .def_property_readonly("converged", [](const ChainSolve& s) { return s.result.converged(); })
      .def_property_readonly("message", [](const ChainSolve& s) { return s.result.message; })
      .def_readonly("position_error", &ChainSolve::position_error)
      .def_readonly("rotation_error", &ChainSolve::rotation_error)
      .def_property_readonly("iterations", [](const ChainSolve& s) { return s.result.iterations; })
      .def_property_readonly("restarts", [](const ChainSolve& s) { return s.result.restarts; })
      .def_property_readonly(
          "time_s", [](const ChainSolve& s) { return s.result.time_s; },
          "wall-clock time of the C++ solve call, s")
      .def_readonly("result", &ChainSolve::result)
      .def("__repr__", [](const ChainSolve& s) {
        return std::string("<ChainSolveResult ") + SolveStatusName(s.result.status) +
               " position_error=" + std::to_string(s.position_error) +
               " rotation_error=" + std::to_string(s.rotation_error) + ">";
      });

  py::class_<ChainBatch>(m, "ChainBatchResult", R"doc(
The answers of ChainIK.solve_many as arrays: q (N, n), converged (N,) bool, position_error (N,)
m, rotation_error (N,) rad, iterations (N,), restarts (N,), time_s (N,) (per C++ solve),
status (list of N strings) and wall_time_s (the whole batch, C++ side).)doc")
      .def_readonly("q", &ChainBatch::q)
      .def_readonly("converged", &ChainBatch::converged)
      .def_readonly("position_error", &ChainBatch::position_error)
      .def_readonly("rotation_error", &ChainBatch::rotation_error)
      .def_readonly("iterations", &ChainBatch::iterations)
      .def_readonly("restarts", &ChainBatch::restarts)
      .def_readonly("time_s", &ChainBatch::time_s)
      .def_property_readonly("status",
                             [](const ChainBatch& b) {
                               py::list names(b.status.size());
                               for (size_t i = 0; i < b.status.size(); ++i) {
                                 names[i] = py::str(SolveStatusName(b.status[i]));
                               }
                               return names;
                             })
      .def_readonly("wall_time_s", &ChainBatch::wall_time_s)
      .def("__len__", [](const ChainBatch& b) { return b.status.size(); });

  py::class_<ChainIk, std::shared_ptr<ChainIk>>(m, "ChainIK", R"doc(
Inverse kinematics of one chain base -> tip for a tip pose given in the base frame (what
tracikpy's IKSolver offers), built exactly as `ikopt bench` builds the problem of ikopt's
default solver: one PoseGoal on the tip (target in the world frame), the DOF outside the chain
locked at mid-limits, the mid-limit seed, position and rotation tolerances = eps.

ChainIK(model, base, tip, floating_base=False, timeout=0.005, eps=1e-5, max_restarts=None,
        solver="default", random_seed=0)

model: a URDF path or an ikopt.Skeleton. With max_restarts=None a solve restarts until
`timeout` seconds (the bench's 5 ms cap; results then depend on the machine's speed when the
first attempts fail); with max_restarts=K >= 0 it makes at most K random restarts of 100
iterations each and the results depend on the inputs only. Restart seed: random_seed (solve),
random_seed + i (solve_many, problem i), as the bench's trial i.)doc")
      .def(py::init([](const py::handle& model, const std::string& base, const std::string& tip,
                       bool floating_base, double timeout, double eps,
                       std::optional<int> max_restarts, const std::string& solver,
                       std::uint64_t random_seed) {
             ChainIkOptions o;
             o.timeout_s = timeout;
             o.eps = eps;
             if (max_restarts) {
               if (*max_restarts < 0) {
                 throw std::invalid_argument(
                     "max_restarts: must be >= 0 (or None for the time cap)");
               }
               o.max_restarts = *max_restarts;
             }
             o.solver = solver;
             o.random_seed = random_seed;
             return std::make_shared<ChainIk>(ModelOf(model, floating_base), base, tip, o);
           }),
           py::arg("model"), py::arg("base"), py::arg("tip"), py::arg("floating_base") = false,
           py::arg("timeout") = 0.005, py::arg("eps") = 1e-5, py::arg("max_restarts") = py::none(),
           py::arg("solver") = "default", py::arg("random_seed") = 0)
      .def_property_readonly("joint_names", &ChainIk::joint_names, "chain DOF, chain order")
      .def_property_readonly("num_joints", [](const ChainIk& ik) { return ik.dofs().size(); })
      .def_property_readonly(
          "dof_indices", [](const ChainIk& ik) { return ik.dofs(); },
          "indices of the chain DOF in the skeleton's q")
      .def_property_readonly("lower", [](const ChainIk& ik) { return FromVector(ik.lower()); })
      .def_property_readonly("upper", [](const ChainIk& ik) { return FromVector(ik.upper()); })
      .def_property_readonly(
          "mid_seed", [](const ChainIk& ik) { return FromVector(ik.mid_seed()); },
          "the default seed: mid-limits")
      .def_property_readonly(
          "base_pose", [](const ChainIk& ik) { return FromPose(ik.base_pose()); },
          "X_WB, the base frame in the world at mid-limits")
      .def_property_readonly(
          "skeleton",
          [](const ChainIk& ik) { return std::const_pointer_cast<Skeleton>(ik.skeleton_ptr()); })
      .def_property_readonly("random_seed",
                             [](const ChainIk& ik) { return ik.options().random_seed; })
      .def(
          "fk",
          [](const ChainIk& ik, const py::handle& q) {
            return FromPose(ik.TipPose(ToVector(q, "q", static_cast<int>(ik.dofs().size()))));
          },
          py::arg("q"), "Pose X_BT (4x4) of the tip in the base frame at chain values q.")
      .def(
          "solve",
          [](const ChainIk& ik, const py::handle& T, const py::handle& seed,
             std::optional<std::uint64_t> random_seed) {
            const Eigen::Isometry3d X_BT = ToPose(T, "T");
            const std::optional<Eigen::VectorXd> s = SeedOf(ik, seed, "seed");
            const std::uint64_t rs = random_seed ? *random_seed : ik.options().random_seed;
            py::gil_scoped_release release;
            return ik.Solve(X_BT, s ? &*s : nullptr, rs);
          },
          py::arg("T"), py::arg("seed") = py::none(), py::arg("random_seed") = py::none(),
          "Solves for the tip pose T (4x4, in the base frame); seed: chain values to start "
          "from (default mid-limits). Returns a ChainSolveResult.")
      .def(
          "solve_many",
          [](const ChainIk& ik, const py::handle& Ts, const py::handle& seeds, int threads,
             std::optional<std::uint64_t> random_seed) {
            const std::vector<Eigen::Isometry3d> targets = ToPoses(Ts, "Ts");
            const int N = static_cast<int>(targets.size());
            const int n = static_cast<int>(ik.dofs().size());
            using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
            RowMajor seed_rows;
            std::optional<Eigen::VectorXd> common;
            if (!seeds.is_none()) {
              const py::array a = ToDoubleArray(seeds, "seeds");
              if (a.ndim() == 1) {
                common = ToVector(a, "seeds", n);
              } else {
                seed_rows = ToMatrix(a, "seeds", N, n);
              }
            }
            ChainBatch b;
            b.q = py::array_t<double>({N, n});
            b.position_error = py::array_t<double>(N);
            b.rotation_error = py::array_t<double>(N);
            b.time_s = py::array_t<double>(N);
            b.converged = py::array_t<bool>(N);
            b.iterations = py::array_t<int>(N);
            b.restarts = py::array_t<int>(N);
            b.status.resize(N);
            ChainBatchOut out;
            out.q = b.q.mutable_data();
            out.position_error = b.position_error.mutable_data();
            out.rotation_error = b.rotation_error.mutable_data();
            out.time_s = b.time_s.mutable_data();
            out.converged = b.converged.mutable_data();
            out.iterations = b.iterations.mutable_data();
            out.restarts = b.restarts.mutable_data();
            out.status = b.status.data();
            const std::uint64_t rs = random_seed ? *random_seed : ik.options().random_seed;
            {
              py::gil_scoped_release release;
              const auto t0 = std::chrono::steady_clock::now();
              ik.SolveMany(targets, seed_rows.size() ? seed_rows.data() : nullptr,
                           common ? &*common : nullptr, threads, rs, out);
              b.wall_time_s =
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            }
            return b;
          },
          py::arg("Ts"), py::arg("seeds") = py::none(), py::arg("threads") = 0,
          py::arg("random_seed") = py::none(),
          R"doc(Solves N tip poses Ts (N, 4, 4) in the base frame over C++ threads (SolveBatch,
without the GIL); problem i uses restart seed random_seed + i (random_seed: this call's, else
the ChainIK's), so the answers are identical for
any thread count (with max_restarts set) and equal to solve(Ts[i], random_seed=random_seed + i).
seeds: None (mid-limits), (n,) for all, or (N, n). threads <= 0: every core. Returns a
ChainBatchResult.)doc");
}

}  // namespace ikopt::python
