// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// The collision protocol behind `ikopt bench --collision`: TRAC-IK's protocol (bench/harness.h)
// on collision-free targets, with the collision goal in the problem, judged by FCL.
//
//   1. Targets: configurations drawn as in the plain protocol (same seeded generator) and
//      redrawn until collision-free: no checked self pair and no (link, obstacle) pair collides
//      according to FCL on the original geometry (bench/fcl_collision_check.h: the URDF's mesh
//      files, not ikopt's hulls), and with a margin m > 0 no such pair is closer than m
//      (fcl::distance; half spaces by collision only): the target itself meets the goal, up
//      to the hulls' difference from the meshes. Deterministic for a seed.
//   2. Problem: ChainProblem's pose goal plus a CollisionGoal (objectives/collision_goal.h:
//      margin, smoothing band, the same allowed pairs and obstacles), soft, weight `weight`, at
//      priority level `level` (0: with the pose goal).
//   3. Success: the plain protocol's strict test (position and rotation error < eps) AND no
//      collision by FCL at the answer.
// The same targets are then solved without the collision goal (step 2 without the goal; the
// same success test), which gives the time ratio and how many answers collide without it.
//
// Units: m, rad; times in µs (wall clock, steady_clock, around the solve only).
// Thread-safety: RunCollisionProtocol is single-threaded and uses only its own state.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "bench/harness.h"
#include "collision/allowed_pairs.h"
#include "collision/collision_model.h"
#include "common/expected.h"
#include "objectives/collision_goal.h"
#include "skeleton/skeleton.h"

namespace ikopt::bench {

struct CollisionBenchOptions {
  /// The plain protocol's options (model, chain, N, eps, cap, seed, solvers); its hooks are
  /// set by RunCollisionProtocol.
  BenchOptions bench;
  std::shared_ptr<const CollisionModel> model;  ///< bound to the skeleton of bench.model_path
  AllowedCollisionMatrix allowed;
  std::vector<CollisionObstacle> obstacles;
  double margin = 0.0;       ///< m, of the goal (0 and level 1: the best measured)
  double smoothing = 0.005;  ///< m, band b of the goal's hinge
  double weight = 1.0;       ///< of the collision term
  int level = 1;             ///< priority level of the collision term
  /// A hard goal instead (every level's constraint, d ≥ margin exactly:
  /// CollisionGoal::ExactMarginTolerance; the default solver then runs NLopt SLSQP).
  bool hard = false;
};

/// The collision-free, strict numbers of one solver of one run.
struct CollisionSolverNumbers {
  std::string solver;
  int strict = 0;           ///< pose within eps (collision or not)
  int solved = 0;           ///< strict AND collision-free by FCL
  int in_collision = 0;     ///< answers in collision by FCL (strict or not)
  double solve_rate = 0.0;  ///< solved / trials
  double mean_us = 0.0, median_us = 0.0, p99_us = 0.0;
};

struct CollisionBenchReport {
  BenchReport with_goal;     ///< the run with the collision goal
  BenchReport without_goal;  ///< the same targets without it
  std::vector<CollisionSolverNumbers> with_numbers, without_numbers;
  int goal_pairs = 0;        ///< residuals of the collision goal
  int fcl_self_pairs = 0, fcl_obstacle_pairs = 0;
  double margin = 0.0, smoothing = 0.0, weight = 1.0;
  int level = 0;
  bool hard = false;
  int num_obstacles = 0;
};

/// Runs both runs. `skeleton` is the model of options.bench.model_path (the same DOF order and
/// frames as the harness loads); errors name the option or the file.
Expected<CollisionBenchReport> RunCollisionProtocol(const CollisionBenchOptions& options,
                                                    std::shared_ptr<const Skeleton> skeleton,
                                                    std::ostream* progress = nullptr);

/// {"model", "dof", "trials", "target_draws", "margin", "smoothing", "level", "hard", "obstacles",
///  "goal_pairs", "fcl_self_pairs", "fcl_obstacle_pairs", "with_goal": [per solver: "solver",
///  "strict", "solved", "solve_rate", "in_collision", "mean_us", "median_us", "p99_us"],
///  "without_goal": [same], "mean_time_ratio" (default solver, with / without)}.
nlohmann::ordered_json ToJson(const CollisionBenchReport& report);
/// A readable table: one row per (solver, run).
std::string ToTable(const CollisionBenchReport& report);

}  // namespace ikopt::bench
