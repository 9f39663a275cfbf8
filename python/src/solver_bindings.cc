// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// ikopt.Problem (solver/problem.h with its bounds and linear constraints), SolverOptions,
// SolveResult, ikopt.solve / ikopt.solve_batch (solver/solver.h, solver/batch.h; the GIL is
// released while C++ solves) and the goal and pose files of io/goal_file.h.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <limits>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "bindings.h"
#include "convert.h"
#include "io/collision_loader.h"
#include "io/goal_file.h"
#include "python_goal.h"
#include "solver/batch.h"
#include "solver/solver.h"
#include "solver/solver_names.h"

namespace py = pybind11;

namespace ikopt::python {

void CheckSolverName(const std::string& name, const std::string& field) {
  const std::vector<std::string> names = SolverNames();
  if (std::find(names.begin(), names.end(), name) != names.end()) return;
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  throw std::invalid_argument(field + ": unknown solver '" + name + "' (known: " + list + ")");
}

namespace {

// The Python goals of a problem (their errors are collected around a solve).
std::vector<const PythonGoal*> PythonGoals(const Problem& p) {
  std::vector<const PythonGoal*> out;
  for (const Term& t : p.terms()) {
    if (auto* g = dynamic_cast<const PythonGoal*>(t.objective.get())) out.push_back(g);
  }
  return out;
}

void RaisePythonGoalErrors(const std::vector<const PythonGoal*>& goals) {
  std::string first;
  for (const PythonGoal* g : goals) {
    const std::string e = g->TakeError();
    if (first.empty()) first = e;
  }
  if (!first.empty()) throw std::runtime_error(first);
}

SolveMode ParseMode(const std::string& s) {
  if (s == "speed") return SolveMode::kSpeed;
  if (s == "distance") return SolveMode::kDistance;
  if (s == "best") return SolveMode::kBest;
  throw std::invalid_argument("mode: expected 'speed', 'distance' or 'best', got '" + s + "'");
}

double GoalErrorMax(const SolveResult& r, double GoalError::*field) {
  double e = 0.0;
  for (const TermReport& t : r.terms) {
    if (!t.preference) e = std::max(e, t.error.*field);
  }
  return e;
}

// Resolves solver name and options: the arguments, else the problem's own.
struct SolveSetup {
  std::string solver;
  SolverOptions options;
};

SolveSetup Setup(const PyProblem& p, const std::optional<std::string>& solver,
                 const std::optional<SolverOptions>& options) {
  SolveSetup s{solver ? *solver : p.solver, options ? *options : p.options};
  CheckSolverName(s.solver, "solver");
  return s;
}

}  // namespace

void BindSolver(py::module_& m) {
  // ---- SolverOptions ----------------------------------------------------------------------
  py::class_<SolverOptions>(m, "SolverOptions", R"doc(
Tolerances, budgets, restarts and the solve mode (solver/solver_options.h).

SolverOptions(**fields): every field below can be given by keyword and set as an attribute.
Determinism: iteration/evaluation/restart limits are the default stop and restarts draw from
std::mt19937_64(seed); time_limit_s (off by default) is the only option that makes a result
depend on the machine's speed.)doc")
      .def(py::init([](py::kwargs kw) {
             SolverOptions o;
             py::object self = py::cast(o);
             for (auto item : kw) {
               const std::string key = py::cast<std::string>(item.first);
               if (!py::hasattr(self, key.c_str()) || key.rfind("_", 0) == 0) {
                 throw std::invalid_argument("SolverOptions: unknown option '" + key + "'");
               }
               self.attr(key.c_str()) = item.second;
             }
             return self.cast<SolverOptions>();
           }),
           "SolverOptions(**fields), e.g. SolverOptions(max_restarts=50, seed=1).")
      .def_readwrite("position_tolerance", &SolverOptions::position_tolerance, "m, per goal")
      .def_readwrite("rotation_tolerance", &SolverOptions::rotation_tolerance, "rad, per goal")
      .def_readwrite("other_tolerance", &SolverOptions::other_tolerance,
                     "|r| of goals whose residual is neither m nor rad")
      .def_readwrite("constraint_tolerance", &SolverOptions::constraint_tolerance,
                     "largest allowed linear-constraint violation")
      .def_readwrite("max_iterations", &SolverOptions::max_iterations, "per attempt")
      .def_readwrite("max_evaluations", &SolverOptions::max_evaluations,
                     "over the whole solve, 0 = no limit")
      .def_readwrite("max_restarts", &SolverOptions::max_restarts,
                     "random restarts after the first attempt from the seed")
      .def_readwrite("time_limit_s", &SolverOptions::time_limit_s,
                     "wall-clock limit of a solve (s), 0 = none")
      .def_readwrite("seed", &SolverOptions::seed, "seed of the restart generator")
      .def_property(
          "mode", [](const SolverOptions& o) { return std::string(SolveModeName(o.mode)); },
          [](SolverOptions& o, const std::string& s) { o.mode = ParseMode(s); },
          "'speed' (first solution), 'distance' (closest to the seed) or 'best' (lowest cost)")
      .def_property(
          "priorities",
          [](const SolverOptions& o) { return std::string(PrioritiesName(o.priorities)); },
          [](SolverOptions& o, const std::string& s) {
            if (!ParsePriorities(s, &o.priorities)) {
              throw std::invalid_argument(
                  "priorities: expected 'lexicographic' or 'weighted', got '" + s + "'");
            }
          },
          "'lexicographic' (each priority level within the solutions of the ones above; the "
          "default) or 'weighted' (one weighted sum of every term)")
      .def_readwrite("max_refine_iterations", &SolverOptions::max_refine_iterations,
                     "iterations per level below 0 in the lexicographic refinement")
      .def_readwrite("num_solutions", &SolverOptions::num_solutions,
                     "> 1: collect up to this many distinct converged solutions")
      .def_readwrite("distinct_tolerance", &SolverOptions::distinct_tolerance)
      .def_readwrite("gradient_tolerance", &SolverOptions::gradient_tolerance)
      .def_readwrite("step_tolerance", &SolverOptions::step_tolerance)
      .def_readwrite("stall_ratio", &SolverOptions::stall_ratio)
      .def_readwrite("stall_steps", &SolverOptions::stall_steps)
      .def_readwrite("dogleg", &SolverOptions::dogleg, "Ceres: dogleg instead of LM")
      .def_readwrite("huber_loss", &SolverOptions::huber_loss, "Ceres: Huber loss scale, 0 = none")
      .def("__repr__", [](const SolverOptions& o) {
        return "<SolverOptions max_iterations=" + std::to_string(o.max_iterations) +
               " max_restarts=" + std::to_string(o.max_restarts) +
               " seed=" + std::to_string(o.seed) + " mode=" + SolveModeName(o.mode) + ">";
      });

  // ---- SolveResult ------------------------------------------------------------------------
  py::class_<TermReport>(m, "TermReport", "One term of a problem at the returned q.")
      .def_readonly("name", &TermReport::name)
      .def_readonly("type", &TermReport::type)
      .def_readonly("weight", &TermReport::weight)
      .def_readonly("hard", &TermReport::hard)
      .def_readonly("preference", &TermReport::preference)
      .def_property_readonly(
          "residual", [](const TermReport& t) { return FromVector(t.residual); },
          "unweighted residual")
      .def_readonly("cost", &TermReport::cost, "weight * |r|^2")
      .def_property_readonly(
          "position_error", [](const TermReport& t) { return t.error.position; }, "m")
      .def_property_readonly(
          "rotation_error", [](const TermReport& t) { return t.error.rotation; }, "rad")
      .def_property_readonly("other_error", [](const TermReport& t) { return t.error.other; })
      .def_readonly("satisfied", &TermReport::satisfied, "within tolerance (preferences: True)")
      .def_readonly("level", &TermReport::level, "the priority level the term was solved at")
      .def("__repr__", [](const TermReport& t) {
        return "<TermReport '" + t.name + "' (" + t.type +
               ") satisfied=" + (t.satisfied ? "True" : "False") + ">";
      });

  py::class_<LevelReport>(m, "LevelReport", "One priority level at the returned q.")
      .def_readonly("level", &LevelReport::level)
      .def_readonly("cost", &LevelReport::cost, "sum of weight * |r|^2 of the level's terms")
      .def_readonly("has_goals", &LevelReport::has_goals,
                    "the level holds goals (not only preferences)")
      .def_readonly("converged", &LevelReport::converged,
                    "goals: all within tolerance; preferences: stationary within the levels above")
      .def_readonly("iterations", &LevelReport::iterations)
      .def("__repr__", [](const LevelReport& l) {
        return "<LevelReport " + std::to_string(l.level) +
               " converged=" + (l.converged ? "True" : "False") + ">";
      });

  py::class_<SolveResult>(m, "SolveResult", R"doc(
The honest answer of a solve (solver/solve_result.h): success is re-checked by ikopt against the
tolerances and bounds. status is one of 'converged', 'best-effort', 'iteration-limit',
'time-limit', 'invalid-input', 'numerical-failure' (see SolveStatusName).)doc")
      .def_property_readonly(
          "q", [](const SolveResult& r) { return FromVector(r.q); },
          "full configuration (num_dofs,), within the bounds")
      .def_property_readonly(
          "status", [](const SolveResult& r) { return std::string(SolveStatusName(r.status)); })
      .def_property_readonly("converged", &SolveResult::converged)
      .def_readonly("message", &SolveResult::message)
      .def_readonly("cost", &SolveResult::cost, "sum of weight * |r|^2 over soft terms")
      .def_readonly("terms", &SolveResult::terms)
      .def_readonly("levels", &SolveResult::levels, "one LevelReport per priority level")
      .def_readonly("max_constraint_violation", &SolveResult::max_constraint_violation)
      .def_readonly("iterations", &SolveResult::iterations)
      .def_readonly("evaluations", &SolveResult::evaluations)
      .def_readonly("restarts", &SolveResult::restarts, "attempts after the first")
      .def_readonly("time_s", &SolveResult::time_s, "wall-clock time of the C++ solve, s")
      .def_property_readonly(
          "position_error",
          [](const SolveResult& r) { return GoalErrorMax(r, &GoalError::position); },
          "largest position error over the goal terms (not preferences), m")
      .def_property_readonly(
          "rotation_error",
          [](const SolveResult& r) { return GoalErrorMax(r, &GoalError::rotation); },
          "largest rotation error over the goal terms (not preferences), rad")
      .def_property_readonly(
          "solutions",
          [](const SolveResult& r) {
            py::list l;
            for (const Eigen::VectorXd& s : r.solutions) l.append(FromVector(s));
            return l;
          },
          "distinct converged solutions (with num_solutions > 1)")
      .def("__repr__", [](const SolveResult& r) {
        return std::string("<SolveResult ") + SolveStatusName(r.status) +
               " iterations=" + std::to_string(r.iterations) +
               " restarts=" + std::to_string(r.restarts) + ">";
      });

  // ---- Problem ----------------------------------------------------------------------------
  // Views on a problem's bounds and linear constraints (they keep the problem alive).
  struct BoundsView {
    PyProblemPtr p;
  };
  struct LinearView {
    PyProblemPtr p;
  };

  py::class_<BoundsView>(m, "JointBounds", R"doc(
The bounds lower <= q <= upper of a problem (constraints/joint_bounds.h): the model's limits,
overridable per problem; lower == upper locks a DOF. Never enforced by clamping.)doc")
      .def(
          "lock",
          [](BoundsView& b, const std::string& dof, double value) {
            b.p->problem.bounds().Lock(b.p->problem.skeleton(), dof, value);
          },
          py::arg("dof"), py::arg("value"), "Locks a DOF (or single-DOF joint) at value.")
      .def(
          "set",
          [](BoundsView& b, const std::string& dof, double lower, double upper) {
            b.p->problem.bounds().Set(b.p->problem.skeleton(), dof, lower, upper);
          },
          py::arg("dof"), py::arg("lower"), py::arg("upper"),
          "Overrides the bounds of one DOF (rad or m; +-inf allowed).")
      .def_property_readonly(
          "lower", [](const BoundsView& b) { return FromVector(b.p->problem.bounds().lower()); })
      .def_property_readonly(
          "upper", [](const BoundsView& b) { return FromVector(b.p->problem.bounds().upper()); })
      .def(
          "is_locked",
          [](const BoundsView& b, const std::string& dof) {
            return b.p->problem.bounds().is_locked(b.p->problem.skeleton().GetDof(dof));
          },
          py::arg("dof"));

  py::class_<LinearView>(m, "LinearConstraints", R"doc(
Linear relations sum_k a_k q_k {=, <=, >=} b between named DOF (constraints/linear_constraints.h).
Only backends that can hold them accept them (the default solver switches to NLopt SLSQP).)doc")
      .def(
          "add",
          [](LinearView& l, const std::map<std::string, double>& coeffs, const std::string& sense,
             double rhs, const std::string& name) {
            std::vector<std::string> dofs;
            std::vector<double> a;
            for (const auto& [k, v] : coeffs) {
              dofs.push_back(k);
              a.push_back(v);
            }
            LinearConstraint::Sense s;
            if (sense == "=" || sense == "==") {
              s = LinearConstraint::Sense::kEqual;
            } else if (sense == "<=") {
              s = LinearConstraint::Sense::kLessEqual;
            } else if (sense == ">=") {
              s = LinearConstraint::Sense::kLessEqual;
              for (double& x : a) x = -x;
              rhs = -rhs;
            } else {
              throw std::invalid_argument("sense: expected '=', '<=' or '>=', got '" + sense + "'");
            }
            const std::string n =
                name.empty()
                    ? "linear#" + std::to_string(l.p->problem.linear_constraints().all().size())
                    : name;
            l.p->problem.linear_constraints().Add(l.p->problem.skeleton(), n, dofs, a, s, rhs);
          },
          py::arg("coeffs"), py::arg("sense"), py::arg("rhs"), py::arg("name") = "",
          "Adds sum(coeffs[dof] * q[dof]) sense rhs; coeffs is {dof name: coefficient}.")
      .def("__len__",
           [](const LinearView& l) { return l.p->problem.linear_constraints().all().size(); });

  py::class_<PyProblem, PyProblemPtr>(m, "Problem", R"doc(
A skeleton, weighted goals, bounds, linear constraints and a seed (solver/problem.h):
minimise sum w_i |r_i(q)|^2 subject to the bounds, the linear constraints and the hard goals.

Problem(skeleton). p.options / p.solver are what ikopt.solve uses when given none (defaults, or
a goal file's "solver" object).)doc")
      .def(py::init([](std::shared_ptr<Skeleton> sk) {
             if (!sk) throw std::invalid_argument("skeleton: None");
             return std::make_shared<PyProblem>(sk);
           }),
           py::arg("skeleton"))
      .def(
          "add",
          [](PyProblem& p, std::shared_ptr<Objective> goal, double weight, const std::string& name,
             std::optional<double> position_tolerance, std::optional<double> rotation_tolerance,
             std::optional<int> priority) {
            if (!goal) throw std::invalid_argument("goal: None");
            if (priority && (*priority < 0 || *priority > kMaxPriority)) {
              throw std::invalid_argument("priority: must be an integer in [0, " +
                                          std::to_string(kMaxPriority) + "]");
            }
            Term& t = p.problem.AddGoal(goal, weight, name);
            if (position_tolerance) t.position_tolerance = *position_tolerance;
            if (rotation_tolerance) t.rotation_tolerance = *rotation_tolerance;
            if (priority) t.priority = *priority;
            return t.name;
          },
          py::arg("goal"), py::arg("weight") = 1.0, py::arg("name") = "",
          py::arg("position_tolerance") = py::none(), py::arg("rotation_tolerance") = py::none(),
          py::arg("priority") = py::none(),
          "Adds a soft goal with weight >= 0; returns the term's name. Per-goal tolerances "
          "(m, rad) override the solver options'. priority: the level (0 = most important; "
          "None = automatic: goals 0, preferences 1); with SolverOptions.priorities = "
          "'lexicographic' (the default) level k is minimised only among the minimisers of the "
          "levels above, and weights matter only inside a level.")
      .def(
          "add_hard",
          [](PyProblem& p, std::shared_ptr<Objective> goal, double tolerance,
             const std::string& name) {
            if (!goal) throw std::invalid_argument("goal: None");
            return p.problem.AddHardGoal(goal, tolerance, name).name;
          },
          py::arg("goal"), py::arg("tolerance") = 1e-6, py::arg("name") = "",
          "Adds a hard goal |r|_inf <= tolerance (a nonlinear constraint; NLopt SLSQP).")
      .def_property_readonly(
          "bounds", [](const PyProblemPtr& p) { return BoundsView{p}; },
          "The problem's JointBounds (lock, set).")
      .def_property_readonly(
          "linear", [](const PyProblemPtr& p) { return LinearView{p}; },
          "The problem's LinearConstraints (add).")
      .def_property(
          "seed", [](const PyProblem& p) { return FromVector(p.problem.seed()); },
          [](PyProblem& p, const py::handle& q) {
            p.problem.set_seed(ToVector(q, "seed", p.problem.skeleton().num_dofs()));
          },
          "The start configuration q0 (default: mid-limits).")
      .def_property_readonly("skeleton",
                             [](const PyProblem& p) {
                               return std::const_pointer_cast<Skeleton>(p.problem.skeleton_ptr());
                             })
      .def_property_readonly(
          "terms",
          [](const PyProblem& p) {
            py::list l;
            for (const Term& t : p.problem.terms()) {
              l.append(py::make_tuple(t.name, t.objective->type(), t.weight, t.hard));
            }
            return l;
          },
          "[(name, type, weight, hard), ...]")
      .def_readwrite("options", &PyProblem::options)
      .def_property(
          "solver", [](const PyProblem& p) { return p.solver; },
          [](PyProblem& p, const std::string& s) {
            CheckSolverName(s, "solver");
            p.solver = s;
          })
      .def("__repr__", [](const PyProblem& p) {
        return "<ikopt.Problem on '" + p.problem.skeleton().name() +
               "': " + std::to_string(p.problem.terms().size()) + " terms>";
      });

  // ---- solving ----------------------------------------------------------------------------
  m.def(
      "solve",
      [](const PyProblem& p, std::optional<std::string> solver,
         std::optional<SolverOptions> options) {
        const SolveSetup s = Setup(p, solver, options);
        const auto goals = PythonGoals(p.problem);
        for (const PythonGoal* g : goals) g->TakeError();
        std::unique_ptr<Solver> sv = MakeSolver(s.solver);
        SolveResult r;
        {
          py::gil_scoped_release release;
          r = sv->Solve(p.problem, s.options);
        }
        RaisePythonGoalErrors(goals);
        return r;
      },
      py::arg("problem"), py::arg("solver") = py::none(), py::arg("options") = py::none(),
      R"doc(Solves a Problem and returns a SolveResult (never raises for a problem that does not
converge: look at result.status). solver: a name of ikopt.solver_names() (default: problem.solver,
"default" unless a goal file said otherwise); options: SolverOptions (default: problem.options).
The GIL is released while C++ solves. Raises ValueError for an unknown solver name, RuntimeError
if a PythonGoal's callable failed.)doc");

  m.def(
      "solve_batch",
      [](const std::vector<PyProblemPtr>& problems, std::optional<std::string> solver,
         std::optional<SolverOptions> options, int threads) {
        if (problems.empty()) return std::vector<SolveResult>{};
        std::vector<const Problem*> ptrs;
        std::vector<const PythonGoal*> goals;
        for (size_t i = 0; i < problems.size(); ++i) {
          if (!problems[i]) {
            throw std::invalid_argument("problems[" + std::to_string(i) + "]: None");
          }
          ptrs.push_back(&problems[i]->problem);
          for (const PythonGoal* g : PythonGoals(problems[i]->problem)) goals.push_back(g);
        }
        const SolveSetup s = Setup(*problems[0], solver, options);
        for (const PythonGoal* g : goals) g->TakeError();
        std::vector<SolveResult> results;
        {
          py::gil_scoped_release release;
          results = SolveBatch(ptrs, s.options, s.solver, threads);
        }
        RaisePythonGoalErrors(goals);
        return results;
      },
      py::arg("problems"), py::arg("solver") = py::none(), py::arg("options") = py::none(),
      py::arg("threads") = 0,
      R"doc(Solves many problems over C++ threads (solver/batch.h) without the GIL and returns
their SolveResults in order. Problem i is solved with options.seed + i, so the results are
bit-identical for any thread count (unless options.time_limit_s is set) and equal to
ikopt.solve(problems[i], options=<options with seed + i>). solver/options default to
problems[0]'s. threads <= 0: every core.)doc");

  m.def("solver_names", &SolverNames, "Every solver name ikopt.solve accepts.");

  // ---- files ------------------------------------------------------------------------------
  auto from_goal_file = [](Expected<GoalFile>&& f) {
    if (!f.ok()) throw std::invalid_argument(f.error());
    GoalFile& g = f.value();
    auto p = std::make_shared<PyProblem>(g.problem.skeleton_ptr());
    p->problem = std::move(g.problem);
    p->options = g.options;
    p->solver = g.solver;
    return p;
  };
  m.def(
      "load_goal_file",
      [from_goal_file](const py::handle& path, std::shared_ptr<Skeleton> sk,
                       const py::handle& collision) {
        if (!sk) throw std::invalid_argument("skeleton: None");
        GoalFileOptions o;
        if (!collision.is_none()) {
          if (!py::isinstance<CollisionSetup>(collision)) {
            throw std::invalid_argument(
                "collision: expected an ikopt.CollisionSetup (load_collision)");
          }
          const auto setup = collision.cast<std::shared_ptr<CollisionSetup>>();
          o.collision_model = setup->model;
          o.allowed = setup->allowed;
        }
        return from_goal_file(ReadGoalFile(ToPath(path, "path"), sk, o));
      },
      py::arg("path"), py::arg("skeleton"), py::arg("collision") = py::none(),
      R"doc(Reads a goal file (docs/goals.md; the files `ikopt solve --goals` reads) into a Problem
whose options and solver are the file's. collision: the CollisionSetup (load_collision) that
"collision" goals check, as `ikopt solve --model URDF` loads it. Raises ValueError with the
reader's one-line message (file, line, JSON path of the field).)doc");
  m.def(
      "parse_goal_file",
      [from_goal_file](const std::string& text, std::shared_ptr<Skeleton> sk,
                       const std::string& source_name) {
        if (!sk) throw std::invalid_argument("skeleton: None");
        return from_goal_file(ParseGoalFile(text, source_name, sk));
      },
      py::arg("text"), py::arg("skeleton"), py::arg("source_name") = "<string>",
      "As load_goal_file, from JSON text.");
  m.def(
      "load_pose_file",
      [](const py::handle& path, const Skeleton& sk, const py::handle& base) {
        const Eigen::VectorXd b =
            base.is_none() ? sk.MidConfiguration() : ToVector(base, "base", sk.num_dofs());
        Expected<Eigen::VectorXd> q = ReadJointValuesFile(ToPath(path, "path"), sk, b);
        if (!q.ok()) throw std::invalid_argument(q.error());
        return FromVector(q.value());
      },
      py::arg("path"), py::arg("skeleton"), py::arg("base") = py::none(),
      "Joint values by name from a pose file (`ikopt solve --out`) or a bare {name: value} "
      "object; DOF not named keep their value from base (default: mid-limits).");
  m.def(
      "pose_json",
      [](const Skeleton& sk, const SolveResult& r, const std::string& solver) {
        return SolvedPoseJson(sk, r, solver);
      },
      py::arg("skeleton"), py::arg("result"), py::arg("solver") = "",
      "The pose file `ikopt solve --out` writes, as a JSON string.");
}

}  // namespace ikopt::python
