// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// numpy <-> Eigen conversions with the checks the bindings need, each failure a
// std::invalid_argument (ValueError in Python) whose message names the argument, e.g.
//   "q: expected shape (9,), got (3, 3)"
//   "T: expected real numbers, got an array of dtype complex128"
//   "T: not finite"
// Every function here needs the GIL (it touches Python objects).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace ikopt::python {

/// A real numeric array (float, int or unsigned dtype; lists and tuples are converted) as a
/// C-contiguous float64 array. Throws naming `field` for None, bool, complex, object or string
/// data.
pybind11::array_t<double> ToDoubleArray(const pybind11::handle& obj, const std::string& field);

/// A vector of `size` finite numbers (size < 0: any length).
Eigen::VectorXd ToVector(const pybind11::handle& obj, const std::string& field, int size = -1);
/// A 3-vector of finite numbers.
Eigen::Vector3d ToVector3(const pybind11::handle& obj, const std::string& field);
/// A (rows, cols) matrix of finite numbers (rows/cols < 0: any).
Eigen::MatrixXd ToMatrix(const pybind11::handle& obj, const std::string& field, int rows, int cols);
/// A 3x3 proper rotation matrix (orthonormal to 1e-6, det +1).
Eigen::Matrix3d ToRotation(const pybind11::handle& obj, const std::string& field);
/// A 4x4 homogeneous rigid transform: finite, a proper rotation block, last row [0, 0, 0, 1].
Eigen::Isometry3d ToPose(const pybind11::handle& obj, const std::string& field);
/// An (N, 4, 4) stack of poses (a single 4x4 is not accepted: pass it as (1, 4, 4)).
std::vector<Eigen::Isometry3d> ToPoses(const pybind11::handle& obj, const std::string& field);

/// A vector as a new float64 numpy array of shape (n,).
pybind11::array_t<double> FromVector(const Eigen::VectorXd& v);
/// A pose as a new float64 numpy array of shape (4, 4).
pybind11::array_t<double> FromPose(const Eigen::Isometry3d& X);
/// A matrix as a new float64 numpy array of shape (rows, cols).
pybind11::array_t<double> FromMatrix(const Eigen::MatrixXd& M);

/// A file path from a str or an os.PathLike (pathlib.Path). Throws naming `field` otherwise.
std::string ToPath(const pybind11::handle& obj, const std::string& field);

/// "(3, 3)" for a shape.
std::string ShapeString(const pybind11::array& a);

}  // namespace ikopt::python
