// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// The solve-rate harness behind `ikopt bench`: the TRAC-IK protocol (Beeson & Ames 2015), with
// ikopt's solvers and Orocos KDL's side by side.
//
// Protocol. N configurations q_i drawn uniformly within the limits of the chain's DOF (seeded
// std::mt19937_64, from raw bits so that every standard library draws the same); target
// X_BT,i = FK of the tip in the base frame at q_i; every solve starts from the mid-point of the
// limits; success = |p_BE − p_BT| < eps (m) AND angle(R_BTᵀ R_BE) < eps (rad), judged by the
// harness itself with ikopt's FK (checked against KDL's in the tests) on the returned joint
// values, whatever the solver claims; one solve is capped at `timeout_s`; times are wall-clock
// (std::chrono::steady_clock) around the solve call only, and the mean counts failures.
// ikopt's solvers are called as Solve(problem, options, &result) into one SolveResult kept
// across the trials (the allocation-free form a tracking loop uses).
// For tests and reproducible runs, `max_restarts` >= 0 replaces the time cap by a work budget
// (below): the solve counts then depend on the inputs only, not on the machine's speed or load.
//
// For ikopt's solvers the problem is one PoseGoal on the tip frame (length scale 1) with the
// target in the world frame, every DOF not between base and tip locked at its mid-limit value
// (JointBounds::Lock), tolerances = eps, options.time_limit_s = timeout_s and restarts until
// the time cap (max_restarts large): ChainProblem and ChainSolverOptions
// (solver/chain_problem.h) build it, as they do for ikopt.ChainIK in Python. The KDL solvers
// (bench/kdl_solvers.h) get the same target in the base frame, the same seed and the same cap.
//
// Per solver: solved, solve rate, mean / median / p99 time (µs, over every solve), the largest
// position and rotation errors among the successes, and the number of answers outside the
// model's joint limits (0 for ikopt's, by construction; reported as they are for the others).
//
// Thread-safety: RunBench is single-threaded and uses only its own state.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "common/expected.h"
#include "solver/chain_problem.h"
#include "solver/solver_options.h"

namespace ikopt::bench {

/// What to run.
struct BenchOptions {
  std::string model_path;      ///< URDF file; empty: the embedded default model (Panda)
  bool floating_base = false;  ///< add a floating joint above the URDF root (Atlas)
  std::string base, tip;       ///< chain; empty: panda_link0 / panda_link8 when the model has them
  int trials = 1000;           ///< N > 0
  /// Solver names: ikopt's (SolverNames()) and the KDL ones; "default" = ikopt's default solver;
  /// "all" = every one. The default solver is always run (added first if not named).
  std::vector<std::string> solvers = {"default", "kdl-nr-jl", "kdl-lma", "kdl-rr"};
  std::vector<std::string> exclude;  ///< names dropped from `solvers` (e.g. after "all")
  double timeout_s = 0.005;          ///< cap of one solve (> 0)
  double eps = 1e-5;                 ///< strict success threshold, m and rad (> 0)
  std::uint64_t seed = 0;            ///< seed of the random configurations (and of restarts)
  bool keep_answers = true;          ///< keep the joint values of every solve (for --dump)
  /// -1 (the default, and `ikopt bench`): the time cap stops a solve, as in TRAC-IK's protocol.
  /// >= 0: a deterministic budget instead, the clock stops nothing: ikopt's solvers make at
  /// most this many random restarts (SolverOptions::max_restarts, kBudgetIterationsPerAttempt
  /// iterations per attempt), KDL's at most kBudgetIterationsPerAttempt × (1 + max_restarts)
  /// iterations (KdlSolver's max_iterations; kdl-rr restarts within them as usual).
  int max_restarts = -1;
  /// > 0: add a posture preference toward the mid-limit seed on the chain DOF with this
  /// stiffness (`ikopt bench --posture W`); it is at priority level 1 under lexicographic
  /// priorities, so the pose goal decides success and the posture picks among the solutions.
  double posture_weight = 0.0;
  Priorities priorities = Priorities::kLexicographic;  ///< ikopt's solvers' SolverOptions

  // Hooks of the collision protocol (bench/collision_protocol.h); all unset: the plain protocol.
  /// Set: each target configuration (the full q, the DOF outside the chain at mid-limit) is
  /// redrawn from the same generator until accept_target(q, &why) is true, at most
  /// max_target_draws times per trial; then RunBench returns an error naming the reason (`why`,
  /// e.g. the pair in collision) given most often.
  std::function<bool(const Eigen::VectorXd& q, std::string* why)> accept_target;
  int max_target_draws = 1000;
  /// Set: called once on the problem of ikopt's solvers after ChainProblem::MakeProblem (adds
  /// terms; term 0 stays the pose goal). KDL's solvers are not affected.
  std::function<void(Problem* problem)> extend_problem;
  /// Set: a solve counts as a success only if also accept_answer(q) (full q) is true; answers
  /// failing it are counted in SolverReport::rejected_answers, whatever their pose error.
  std::function<bool(const Eigen::VectorXd& q)> accept_answer;
};

/// Iterations of one attempt under a deterministic budget (BenchOptions::max_restarts >= 0).
constexpr int kBudgetIterationsPerAttempt = kChainBudgetIterationsPerAttempt;

/// Every solver `--solvers all` runs: SolverNames() then KdlSolverNames().
std::vector<std::string> AllSolverNames();
/// Expands "all", checks every name, removes the names in `excluded` (never "default") and puts
/// "default" first (added if absent); duplicates are dropped. Throws std::invalid_argument naming
/// "--solvers" and the unknown name.
std::vector<std::string> ResolveSolverNames(const std::vector<std::string>& requested,
                                            const std::vector<std::string>& excluded = {});

/// One solve.
struct SolveRecord {
  int trial = 0;
  bool success = false;
  double time_us = 0.0;
  double position_error = 0.0;  ///< m
  double rotation_error = 0.0;  ///< rad
  bool outside_limits = false;  ///< some joint value outside the model's limits
  bool rejected = false;        ///< BenchOptions::accept_answer said no
  Eigen::VectorXd q;            ///< returned chain joint values (chain DOF order), if kept
};

/// The summary of one solver.
struct SolverReport {
  std::string solver;
  bool is_default = false;
  int solved = 0;
  double solve_rate = 0.0;  ///< solved / trials
  double mean_us = 0.0, median_us = 0.0, p99_us = 0.0;
  double max_pos_err = 0.0;  ///< m, over successes (0 if none)
  double max_rot_err = 0.0;  ///< rad, over successes
  int limit_violations = 0;  ///< answers outside the joint limits
  int rejected_answers = 0;  ///< answers BenchOptions::accept_answer rejected (0 if unset)
  std::vector<SolveRecord> records;
};

struct BenchReport {
  std::string model;  ///< the model's name (URDF robot name)
  std::string base, tip;
  int dof = 0;  ///< chain DOF
  int trials = 0;
  double eps = 0.0, timeout_s = 0.0;
  int max_restarts = -1;  ///< BenchOptions::max_restarts (>= 0: budget, no time cap)
  double posture_weight = 0.0;  ///< BenchOptions::posture_weight
  Priorities priorities = Priorities::kLexicographic;
  std::uint64_t seed = 0;
  std::vector<std::string> joint_names;    ///< chain DOF names, in chain order
  std::vector<Eigen::Isometry3d> targets;  ///< X_BT per trial
  std::vector<Eigen::VectorXd> target_q;   ///< the chain values each target is the FK of
  long target_draws = 0;                   ///< configurations drawn (> trials: some rejected)
  std::vector<SolverReport> results;
};

/// Runs the protocol. Bad options and models come back as errors naming the option or file.
/// `progress` (optional) receives one line per solver as it finishes.
Expected<BenchReport> RunBench(const BenchOptions& options, std::ostream* progress = nullptr);

/// The summary statistics of a set of records (fills every SolverReport field but solver,
/// is_default, records). Exposed for tests.
void Summarize(const std::vector<SolveRecord>& records, SolverReport* report);

/// JSON as docs/DESIGN.md specifies: {"model", "dof", "trials", "results": [{"solver", "solved",
/// "solve_rate", "mean_us", "median_us", "p99_us", "max_pos_err", "max_rot_err",
/// "limit_violations", "default"}]}.
nlohmann::ordered_json ToJson(const BenchReport& report);
/// A readable table (one row per solver) with a header line naming model, chain, N, eps, cap.
std::string ToTable(const BenchReport& report);
/// The per-solver summary as CSV (same columns as the JSON results).
std::string ToSummaryCsv(const BenchReport& report);
/// A Markdown table (one row per solver: N, solved, rate, mean / median / p99 µs, largest
/// errors, answers outside the limits) under a "#### model: base -> tip" line.
std::string ToMarkdown(const BenchReport& report);
/// One row per solve: solver,trial,success,x,y,z,qx,qy,qz,qw,<joint names...> (target pose in
/// the base frame, metres; returned joint values). Needs keep_answers.
std::string ToDumpCsv(const BenchReport& report);
/// Bars of solve rate and mean time per solver, and the share of trials solved within a time t
/// against t (log scale) per solver.
std::string ToSvg(const BenchReport& report);

}  // namespace ikopt::bench
