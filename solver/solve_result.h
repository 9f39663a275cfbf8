// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// SolveResult: the honest answer of a solve. Success is re-checked by ikopt against the
// tolerances and the bounds, never taken from a backend's return code.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "objectives/objective.h"

namespace ikopt {

enum class SolveStatus {
  kConverged,         ///< every goal within tolerance, every constraint held
  kBestEffort,        ///< attempts reached stationary points without meeting the goals
                      ///< (unreachable or conflicting goals): the closest pose found
  kIterationLimit,    ///< iteration/evaluation budget ran out while still progressing
  kTimeLimit,         ///< the optional wall-clock limit ran out
  kInvalidInput,      ///< the problem or options are malformed (message names the field)
  kNumericalFailure,  ///< a backend failed numerically (NaN guarded, message says where)
};

const char* SolveStatusName(SolveStatus status);

/// Per-term report at the returned θ.
struct TermReport {
  std::string name;
  std::string type;
  double weight = 1.0;
  bool hard = false;
  bool preference = false;
  int level = 0;             ///< the priority level the term was solved at
  Eigen::VectorXd residual;  ///< unweighted
  double cost = 0.0;         ///< weight · |r|²
  GoalError error;
  bool satisfied = false;    ///< within tolerance (preferences: always true)
};

/// Per-priority-level report (one entry per level present, most important first).
struct LevelReport {
  int level = 0;          ///< the level number (Term::priority, or the automatic one)
  double cost = 0.0;      ///< Σ weight · |r|² of the level's soft terms at q
  bool has_goals = false;  ///< the level holds goal (non-preference) terms
  /// Goal levels: every goal of the level within tolerance. Preference-only levels: the
  /// refinement reached stationarity within the solution set of the levels above.
  bool converged = false;
  int iterations = 0;     ///< refinement iterations spent on this level (level 0: the attempts')
};

/// The closest checked pair of the problem's collision goals (objectives/collision_goal.h) at
/// the returned θ: the minimum signed distance over every pair of every collision term, found by
/// the narrow phase (no broad-phase cut), with its witness points (p_WB − p_WA = distance · n).
struct CollisionReport {
  std::string term;   ///< the collision term's name
  std::string a, b;   ///< link names, or link and obstacle name
  double distance = 0.0;  ///< signed, m (negative: penetration depth)
  Eigen::Vector3d p_WA = Eigen::Vector3d::Zero();  ///< witness on a, world frame, m
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();  ///< witness on b, world frame, m
  double margin = 0.0;  ///< the term's margin, m
  int num_pairs = 0;    ///< pairs checked by all collision terms together
};

struct [[nodiscard]] SolveResult {
  Eigen::VectorXd q;  ///< full configuration (num_dofs), within the bounds
  SolveStatus status = SolveStatus::kInvalidInput;
  std::string message;
  double cost = 0.0;  ///< Σ weight · |r|² over soft terms at q
  std::vector<TermReport> terms;
  std::vector<LevelReport> levels;
  double max_constraint_violation = 0.0;  ///< bounds and linear constraints
  int iterations = 0;
  int evaluations = 0;
  int restarts = 0;  ///< attempts after the first
  double time_s = 0.0;
  /// With SolverOptions::num_solutions > 1: distinct converged solutions (q is the first).
  std::vector<Eigen::VectorXd> solutions;
  /// Set when the problem has a collision goal and q is a full configuration; filled by the
  /// solver driver (solver/solver.h) after the solve.
  std::optional<CollisionReport> collision;

  bool converged() const { return status == SolveStatus::kConverged; }
};

}  // namespace ikopt
