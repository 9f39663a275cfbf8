// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// The registry of local solvers by name (solver/backends.cc): one line per backend.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "solver/local_solver.h"

namespace ikopt {

/// A local solver by name, nullptr if unknown. "default" is not a local solver (see solver.h).
std::unique_ptr<LocalSolver> MakeLocalSolver(const std::string& name);
/// Every local-solver name, in the order `ikopt bench --solvers all` runs them.
std::vector<std::string> LocalSolverNames();

}  // namespace ikopt
