// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// The _ikopt extension module: the C++ API of ikopt one-to-one, with numpy arrays in and out.
// The Python package `ikopt` (python/ikopt/__init__.py) re-exports it.
#include <pybind11/pybind11.h>

#include "bindings.h"

PYBIND11_MODULE(_ikopt, m) {
  m.doc() =
      "ikopt: inverse kinematics as nonlinear programming (Zhao & Badler 1994).\n\n"
      "Goals are residual terms with analytic Jacobians on an immutable Skeleton; a Problem "
      "holds weighted goals, joint bounds and linear constraints; ikopt.solve runs a solver "
      "(projected Levenberg-Marquardt by default, Ceres, NLopt, Jacobian baselines). Units: "
      "metres and radians; poses are 4x4 numpy arrays (the pose of a frame in the world frame "
      "unless stated otherwise).";
  m.attr("__version__") = IKOPT_VERSION;
  ikopt::python::BindSkeleton(m);
  ikopt::python::BindGoals(m);
  ikopt::python::BindCollision(m);
  ikopt::python::BindSolver(m);
  ikopt::python::BindChainIk(m);
  ikopt::python::BindBvh(m);
  ikopt::python::BindRetarget(m);
}
