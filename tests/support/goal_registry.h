// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// The registry of every goal type ikopt ships: one factory per type that builds a randomised
// instance ATTAINED at a given configuration (its residual is zero there). The conformance test
// (tests/objectives_conformance_test.cc) runs every factory on several models, and compares the
// registry's type names with the goal-file reader's (io/goal_file.h), so a goal type that is
// added to the reader but not here (or the other way round) fails the build's tests.
// The goal benchmark (bench/objectives_benchmark.cc) uses the same registry.
//
// Depends only on ikopt (no GoogleTest), so benchmarks can compile it too.
#pragma once

#include <functional>
#include <random>
#include <string>
#include <vector>

#include "objectives/objective.h"

namespace ikopt::testing {

/// Builds an instance whose residual is zero at the configuration `kin` was updated to;
/// random parameters (frames, axes, bands, ...) are drawn from rng.
using GoalMaker =
    std::function<ObjectivePtr(const Skeleton& skeleton, const Kinematics& kin, std::mt19937_64&)>;

struct GoalFactory {
  std::string type;  ///< equals the built objective's type() and its goal-file name
  GoalMaker make;
};

/// One factory per goal type, sorted by type name.
std::vector<GoalFactory> AllGoalFactories();

/// A uniformly random configuration within the skeleton's limits (±π rad / ±1 m where a limit
/// is infinite). Deterministic for a given rng state.
Eigen::VectorXd RandomGoalConfiguration(const Skeleton& skeleton, std::mt19937_64& rng);

}  // namespace ikopt::testing
