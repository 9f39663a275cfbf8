// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Goal files: a JSON description of a Problem (goals, weights, hard goals, tolerances, bound
// overrides, locked joints, linear constraints, seed) and a subset of SolverOptions, as read by
// `ikopt solve --goals FILE.json`; and the JSON pose a solve writes (`ikopt solve --out`).
// The format of every goal is the contract in docs/goals.md.
//
// Errors are Expected<> values, never exceptions: they name the file, the line of the value at
// fault when it can be found, and the JSON path of the field, e.g.
//   "reach.json:14: goals[2].target: expected 3 numbers"
//   "reach.json:9: goals[0].frame: unknown frame 'panda_hnd'"
// Unknown keys are errors too (a misspelt "weigth" is never silently ignored).
//
// JSON is parsed by io/json_document.h (private, nlohmann_json behind it), as for every JSON file
// of ikopt: a duplicate key, a number out of range, nesting beyond 100 levels and syntax errors
// are errors at their line too. This header needs Eigen and ikopt. Thread-safety: every function is reentrant (no shared state).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "collision/allowed_pairs.h"
#include "collision/collision_model.h"
#include "common/expected.h"
#include "objectives/collision_goal.h"
#include "solver/problem.h"
#include "solver/solve_result.h"
#include "solver/solver_options.h"

namespace ikopt {

/// What a goal file describes.
struct GoalFile {
  Problem problem;                 ///< goals, bounds, locked joints, linear constraints, seed
  SolverOptions options;           ///< SolverOptions{} overridden by the file's "solver" object
  std::string solver = "default";  ///< "solver.name" (a name MakeSolver accepts)
};

/// Inputs of a goal file besides the skeleton: the collision geometry and allowed pairs that a
/// "collision" goal checks (io/collision_loader.h loads them), and the folder that relative mesh
/// obstacle files resolve against (ReadGoalFile: the goal file's folder when left empty).
struct GoalFileOptions {
  std::shared_ptr<const CollisionModel> collision_model;
  AllowedCollisionMatrix allowed;
  std::string base_dir;
};

/// Reads a goal file for `skeleton` (non-null; frames and joints are resolved against it).
Expected<GoalFile> ReadGoalFile(const std::string& path, std::shared_ptr<const Skeleton> skeleton);
/// Parses goal-file text; `source_name` stands for the file name in messages.
Expected<GoalFile> ParseGoalFile(const std::string& json_text, const std::string& source_name,
                                 std::shared_ptr<const Skeleton> skeleton);

/// As above, with collision geometry (and a folder for mesh obstacles).
Expected<GoalFile> ReadGoalFile(const std::string& path, std::shared_ptr<const Skeleton> skeleton,
                                const GoalFileOptions& options);
Expected<GoalFile> ParseGoalFile(const std::string& json_text, const std::string& source_name,
                                 std::shared_ptr<const Skeleton> skeleton,
                                 const GoalFileOptions& options);

/// An obstacle file (`ikopt bench --collision --obstacles FILE.json`):
///   {"obstacles": [<obstacle>, ...], "comment": ...}
/// each <obstacle> exactly as in a "collision" goal's "obstacles" (docs/goals.md#collision);
/// relative mesh files resolve against the file's folder. Errors name the file, line and field
/// ("obst.json:3: obstacles[0].radius: ...").
Expected<std::vector<CollisionObstacle>> ReadObstacleFile(const std::string& path,
                                                          std::shared_ptr<const Skeleton> skeleton);
Expected<std::vector<CollisionObstacle>> ParseObstacleFile(const std::string& json_text,
                                                           const std::string& source_name,
                                                           std::shared_ptr<const Skeleton> skeleton,
                                                           const std::string& base_dir);

/// The "type" names the goal-file reader knows, sorted (one per goal class of objectives/).
std::vector<std::string> GoalFileGoalTypes();

/// Joint values by DOF name, as a pose file holds them ({"joints": {"name": value, ...}}, the
/// writer's format, so a solved pose can seed the next solve) or as a bare {"name": value}
/// object. DOF not named keep their value from `base` (size num_dofs()). Used for
/// `ikopt solve --seed FILE.json`.
Expected<Eigen::VectorXd> ParseJointValues(const std::string& json_text,
                                           const std::string& source_name, const Skeleton& skeleton,
                                           const Eigen::VectorXd& base);
Expected<Eigen::VectorXd> ReadJointValuesFile(const std::string& path, const Skeleton& skeleton,
                                              const Eigen::VectorXd& base);

/// The pose file of a solve:
///   {"status": "converged", "converged": true, "message": ..., "solver": ..., "cost": ...,
///    "iterations": ..., "evaluations": ..., "restarts": ..., "time_s": ...,
///    "max_constraint_violation": ...,
///    "joints": {"<dof name>": value, ...}            (DOF order; rad or m)
///    "terms": [{"name", "type", "weight", "hard", "preference", "satisfied", "cost",
///               "position_error", "rotation_error", "other_error", "residual": [...]}, ...],
///    "collision": {"term", "a", "b", "distance", "margin", "p_WA": [x, y, z],
///                  "p_WB": [x, y, z], "pairs"}   (only with a collision goal: the closest pair,
///                                                 SolveResult::collision; m, world frame)
///    "solutions": [{"<dof name>": value, ...}, ...]}   (only with several solutions)
/// Non-finite numbers are written as null.
std::string SolvedPoseJson(const Skeleton& skeleton, const SolveResult& result,
                           const std::string& solver_name = "");
/// Writes SolvedPoseJson to `path`; the value is true on success, the error names the file.
Expected<bool> WriteSolvedPoseFile(const std::string& path, const Skeleton& skeleton,
                                   const SolveResult& result, const std::string& solver_name = "");

}  // namespace ikopt
