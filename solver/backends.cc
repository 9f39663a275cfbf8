// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "solver/backends.h"

#include "solver/lm_solver.h"

namespace ikopt {

std::unique_ptr<LocalSolver> MakeLocalSolver(const std::string& name) {
  if (name == "lm") return std::make_unique<LmSolver>();
  return nullptr;
}

std::vector<std::string> LocalSolverNames() { return {"lm"}; }

}  // namespace ikopt
