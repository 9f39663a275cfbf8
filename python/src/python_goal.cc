// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "python_goal.h"

#include <cmath>
#include <stdexcept>

#include "convert.h"

namespace py = pybind11;

namespace ikopt::python {

PythonGoal::PythonGoal(int num_dofs, int num_residuals, py::object residual, py::object jacobian,
                       bool preference, std::string name)
    : n_(num_dofs),
      m_(num_residuals),
      residual_(std::move(residual)),
      jacobian_(std::move(jacobian)),
      preference_(preference),
      name_(std::move(name)) {
  if (m_ <= 0) throw std::invalid_argument("num_residuals: must be > 0");
  if (!PyCallable_Check(residual_.ptr())) throw std::invalid_argument("residual: not callable");
  if (!PyCallable_Check(jacobian_.ptr())) throw std::invalid_argument("jacobian: not callable");
}

PythonGoal::~PythonGoal() {
  // The last owner may be a worker thread of a batch: drop the callables under the GIL.
  py::gil_scoped_acquire gil;
  residual_ = py::object();
  jacobian_ = py::object();
}

std::string PythonGoal::TakeError() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::string e;
  e.swap(error_);
  return e;
}

void PythonGoal::Evaluate(const Kinematics& kin, Eigen::Ref<Eigen::VectorXd> r,
                          Eigen::Ref<Eigen::MatrixXd>* J) const {
  std::string failure;
  {
    py::gil_scoped_acquire gil;
    try {
      const py::array_t<double> q = FromVector(kin.q());
      const py::object r_obj = residual_(q);
      r = ToVector(r_obj, name_ + ": residual(q)", m_);
      if (J) {
        const py::object j_obj = jacobian_(q);
        *J += ToMatrix(j_obj, name_ + ": jacobian(q)", m_, n_);
      }
    } catch (py::error_already_set& e) {
      failure = name_ + ": " + e.what();
    } catch (const std::exception& e) {
      failure = e.what();
    }
  }
  if (failure.empty()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (error_.empty()) error_ = failure;
  }
  throw std::runtime_error(failure);
}

}  // namespace ikopt::python
