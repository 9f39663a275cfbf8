// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// PythonGoal: a goal whose residual r(θ) ∈ R^m and Jacobian ∂r/∂θ (m × num_dofs) are Python
// callables of the full configuration θ (a float64 numpy array, rad or m). Each evaluation
// takes the GIL, so a Python goal is much slower than a built-in one and serialises the
// threads of a batch; use it for prototyping, then write the goal in C++.
//
// Errors: a callable that raises, or returns the wrong shape or a non-finite number, stops the
// solve (the solver reports a numerical failure); the Python error is kept here and the
// binding re-raises it as RuntimeError after the solve (TakeError).
//
// ErrorOf is the default (|r| as "other" error, tested against other_tolerance).
// Thread-safety: Evaluate may run on any thread; it acquires the GIL itself.
#pragma once

#include <pybind11/pybind11.h>

#include <mutex>
#include <string>

#include "objectives/objective.h"

namespace ikopt::python {

class PythonGoal final : public Objective {
 public:
  /// Throws std::invalid_argument on m <= 0 or a callable that is not callable.
  PythonGoal(int num_dofs, int num_residuals, pybind11::object residual, pybind11::object jacobian,
             bool preference, std::string name);
  ~PythonGoal() override;

  std::string type() const override { return "python"; }
  int num_residuals() const override { return m_; }
  void Evaluate(const Kinematics& kin, Eigen::Ref<Eigen::VectorXd> r,
                Eigen::Ref<Eigen::MatrixXd>* J) const override;
  bool is_preference() const override { return preference_; }
  const std::string& name() const { return name_; }

  /// The first error since the last call ("" if none), and clears it.
  std::string TakeError() const;

 private:
  int n_, m_;
  pybind11::object residual_, jacobian_;
  bool preference_;
  std::string name_;
  mutable std::mutex mutex_;
  mutable std::string error_;
};

}  // namespace ikopt::python
