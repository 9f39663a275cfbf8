// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// The names MakeSolver (solver/solver.h) accepts, for readers that validate a solver name
// without running a solve (io/ goal files). The list and what each name means: solver/solver.h.
//
// Thread-safety: reentrant.
#pragma once

#include <string>
#include <vector>

namespace ikopt {

/// Every name MakeSolver accepts, "default" first.
std::vector<std::string> SolverNames();

}  // namespace ikopt
