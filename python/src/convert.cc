// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "convert.h"

#include <cmath>
#include <stdexcept>

#include "objectives/check.h"

namespace py = pybind11;

namespace ikopt::python {

namespace {

[[noreturn]] void Fail(const std::string& message) { throw std::invalid_argument(message); }

std::string Shape(std::initializer_list<int> dims) {
  std::string s = "(";
  int k = 0;
  for (int d : dims) {
    if (k++) s += ", ";
    s += d < 0 ? std::string("n") : std::to_string(d);
  }
  if (dims.size() == 1) s += ",";
  return s + ")";
}

void CheckFinite(const double* data, py::ssize_t n, const std::string& field) {
  for (py::ssize_t i = 0; i < n; ++i) {
    if (!std::isfinite(data[i])) Fail(field + ": not finite (NaN or infinity)");
  }
}

}  // namespace

std::string ShapeString(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t k = 0; k < a.ndim(); ++k) {
    if (k) s += ", ";
    s += std::to_string(a.shape(k));
  }
  if (a.ndim() == 1) s += ",";
  return s + ")";
}

py::array_t<double> ToDoubleArray(const py::handle& obj, const std::string& field) {
  // The common case first, without a conversion or a dtype object: a C-contiguous float64
  // ndarray is used as it is.
  if (py::array_t<double, py::array::c_style>::check_(obj)) {
    return py::reinterpret_borrow<py::array_t<double>>(obj);
  }
  if (obj.is_none()) Fail(field + ": expected an array of numbers, got None");
  py::array a;
  if (py::isinstance<py::array>(obj)) {
    a = py::reinterpret_borrow<py::array>(obj);
  } else {
    try {
      a = py::array::ensure(obj);
    } catch (const py::error_already_set&) {
      a = py::array();
    }
    if (!a) {
      PyErr_Clear();
      Fail(field + ": expected an array of numbers, got " +
           std::string(py::str(py::type::handle_of(obj).attr("__name__"))));
    }
  }
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u') {
    Fail(field + ": expected real numbers, got an array of dtype " +
         std::string(py::str(a.dtype())));
  }
  return py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
}

Eigen::VectorXd ToVector(const py::handle& obj, const std::string& field, int size) {
  const py::array_t<double> a = ToDoubleArray(obj, field);
  if (a.ndim() != 1 || (size >= 0 && a.shape(0) != size)) {
    Fail(field + ": expected shape " + Shape({size}) + ", got " + ShapeString(a));
  }
  CheckFinite(a.data(), a.size(), field);
  return Eigen::Map<const Eigen::VectorXd>(a.data(), a.shape(0));
}

Eigen::Vector3d ToVector3(const py::handle& obj, const std::string& field) {
  return ToVector(obj, field, 3);
}

Eigen::MatrixXd ToMatrix(const py::handle& obj, const std::string& field, int rows, int cols) {
  const py::array_t<double> a = ToDoubleArray(obj, field);
  if (a.ndim() != 2 || (rows >= 0 && a.shape(0) != rows) || (cols >= 0 && a.shape(1) != cols)) {
    Fail(field + ": expected shape " + Shape({rows, cols}) + ", got " + ShapeString(a));
  }
  CheckFinite(a.data(), a.size(), field);
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  return Eigen::Map<const RowMajor>(a.data(), a.shape(0), a.shape(1));
}

Eigen::Matrix3d ToRotation(const py::handle& obj, const std::string& field) {
  const Eigen::Matrix3d R = ToMatrix(obj, field, 3, 3);
  check::Rotation(R, field);
  return R;
}

namespace {

Eigen::Isometry3d PoseFromRowMajor(const double* d, const std::string& field) {
  CheckFinite(d, 16, field);
  if (d[12] != 0.0 || d[13] != 0.0 || d[14] != 0.0 || d[15] != 1.0) {
    Fail(field + ": the last row of a 4x4 pose must be [0, 0, 0, 1]");
  }
  Eigen::Matrix3d R;
  R << d[0], d[1], d[2], d[4], d[5], d[6], d[8], d[9], d[10];
  check::Rotation(R, field);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = Eigen::Vector3d(d[3], d[7], d[11]);
  return X;
}

}  // namespace

Eigen::Isometry3d ToPose(const py::handle& obj, const std::string& field) {
  const py::array_t<double> a = ToDoubleArray(obj, field);
  if (a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4) {
    Fail(field + ": expected shape (4, 4), got " + ShapeString(a));
  }
  return PoseFromRowMajor(a.data(), field);
}

std::vector<Eigen::Isometry3d> ToPoses(const py::handle& obj, const std::string& field) {
  const py::array_t<double> a = ToDoubleArray(obj, field);
  if (a.ndim() != 3 || a.shape(1) != 4 || a.shape(2) != 4) {
    Fail(field + ": expected shape (N, 4, 4), got " + ShapeString(a));
  }
  std::vector<Eigen::Isometry3d> poses;
  poses.reserve(a.shape(0));
  for (py::ssize_t i = 0; i < a.shape(0); ++i) {
    poses.push_back(PoseFromRowMajor(a.data() + 16 * i, field + "[" + std::to_string(i) + "]"));
  }
  return poses;
}

std::string ToPath(const py::handle& obj, const std::string& field) {
  if (py::isinstance<py::str>(obj)) return py::cast<std::string>(obj);
  if (py::hasattr(obj, "__fspath__")) {
    const py::object p = py::module_::import("os").attr("fspath")(obj);
    if (py::isinstance<py::str>(p)) return py::cast<std::string>(p);
  }
  Fail(field + ": expected a path (str or os.PathLike), got " +
       std::string(py::str(py::type::handle_of(obj).attr("__name__"))));
}

py::array_t<double> FromVector(const Eigen::VectorXd& v) {
  py::array_t<double> a(v.size());
  for (Eigen::Index i = 0; i < v.size(); ++i) a.mutable_data()[i] = v[i];
  return a;
}

py::array_t<double> FromPose(const Eigen::Isometry3d& X) {
  py::array_t<double> a({4, 4});
  double* d = a.mutable_data();
  const Eigen::Matrix4d M = X.matrix();
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) d[4 * r + c] = M(r, c);
  }
  return a;
}

py::array_t<double> FromMatrix(const Eigen::MatrixXd& M) {
  py::array_t<double> a({static_cast<py::ssize_t>(M.rows()), static_cast<py::ssize_t>(M.cols())});
  double* d = a.mutable_data();
  for (Eigen::Index r = 0; r < M.rows(); ++r) {
    for (Eigen::Index c = 0; c < M.cols(); ++c) d[M.cols() * r + c] = M(r, c);
  }
  return a;
}

}  // namespace ikopt::python
