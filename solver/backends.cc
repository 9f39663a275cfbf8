// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "solver/backends.h"

#include "solver/jacobian_methods.h"
#include "solver/lm_solver.h"

namespace ikopt {

std::unique_ptr<LocalSolver> MakeLocalSolver(const std::string& name) {
  if (name == "lm") return std::make_unique<LmSolver>();
  for (JacobianMethod m :
       {JacobianMethod::kTranspose, JacobianMethod::kPseudoInverse,
        JacobianMethod::kDampedLeastSquares, JacobianMethod::kAdaptiveDamping,
        JacobianMethod::kSelectiveDamping}) {
    if (name == JacobianMethodName(m)) return std::make_unique<JacobianMethodSolver>(m);
  }
  return nullptr;
}

std::vector<std::string> LocalSolverNames() {
  return {"lm", "jt", "pinv", "dls", "dls-adaptive", "sdls"};
}

}  // namespace ikopt
