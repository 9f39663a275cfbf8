// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "solver/backends.h"

#include "solver/ceres_solver.h"
#include "solver/jacobian_methods.h"
#include "solver/lm_solver.h"
#include "solver/nlopt_solver.h"

namespace ikopt {

std::unique_ptr<LocalSolver> MakeLocalSolver(const std::string& name) {
  if (name == "lm") return std::make_unique<LmSolver>();
  if (name == "ceres") return std::make_unique<CeresSolver>(false);
  if (name == "ceres-dogleg") return std::make_unique<CeresSolver>(true);
  if (name == "nlopt") return std::make_unique<NloptSolver>(NloptAlgorithm::kSlsqp, "nlopt");
  if (name == "nlopt-slsqp") return std::make_unique<NloptSolver>(NloptAlgorithm::kSlsqp);
  if (name == "nlopt-lbfgs") return std::make_unique<NloptSolver>(NloptAlgorithm::kLbfgs);
  if (name == "nlopt-mma") return std::make_unique<NloptSolver>(NloptAlgorithm::kMma);
  if (name == "nlopt-ccsaq") return std::make_unique<NloptSolver>(NloptAlgorithm::kCcsaq);
  for (JacobianMethod m :
       {JacobianMethod::kTranspose, JacobianMethod::kPseudoInverse,
        JacobianMethod::kDampedLeastSquares, JacobianMethod::kAdaptiveDamping,
        JacobianMethod::kSelectiveDamping}) {
    if (name == JacobianMethodName(m)) return std::make_unique<JacobianMethodSolver>(m);
  }
  return nullptr;
}

std::vector<std::string> LocalSolverNames() {
  return {"lm",          "ceres",        "ceres-dogleg", "nlopt", "nlopt-slsqp",
          "nlopt-lbfgs", "nlopt-mma",    "nlopt-ccsaq",  "jt",    "pinv",
          "dls",         "dls-adaptive", "sdls"};
}

}  // namespace ikopt
