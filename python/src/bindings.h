// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// The pieces of the _ikopt extension module, one Bind* per file, and the Python-side Problem
// (a C++ Problem plus the solver options and name a goal file carries).
#pragma once

#include <pybind11/pybind11.h>

#include <memory>
#include <string>

#include "solver/problem.h"
#include "solver/solver_options.h"

namespace ikopt::python {

/// What `ikopt.Problem` holds: the problem, and the options and solver name that `ikopt.solve`
/// uses when none are passed (SolverOptions{} and "default", or a goal file's "solver" object).
struct PyProblem {
  explicit PyProblem(std::shared_ptr<const Skeleton> skeleton) : problem(std::move(skeleton)) {}
  Problem problem;
  SolverOptions options;
  std::string solver = "default";
};
using PyProblemPtr = std::shared_ptr<PyProblem>;

void BindSkeleton(pybind11::module_& m);  // skeleton_bindings.cc
void BindGoals(pybind11::module_& m);     // goal_bindings.cc
void BindSolver(pybind11::module_& m);    // solver_bindings.cc
void BindChainIk(pybind11::module_& m);   // chain_bindings.cc
void BindBvh(pybind11::module_& m);       // bvh_bindings.cc
void BindRetarget(pybind11::module_& m);  // retarget_bindings.cc
void BindCollision(pybind11::module_& m);  // collision_bindings.cc

/// Throws std::invalid_argument naming `field` unless `name` is a solver MakeSolver knows.
void CheckSolverName(const std::string& name, const std::string& field);

}  // namespace ikopt::python
