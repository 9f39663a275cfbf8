// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// ChainIk: one chain base -> tip of a skeleton, solved for a tip pose given in the base frame,
// TRAC-IK style (what tracikpy offers), built exactly as `ikopt bench` builds the problem of
// ikopt's solvers (bench/harness.cc, RunBench), so that the answers are bit-identical to the
// harness's for the same target, seed and options:
//   - one PoseGoal on the tip frame (PoseGoal's default length scale), weight 1, named "tip",
//     target X_WT = X_WB * X_BT in the world frame, where X_WB is the pose of the base frame at
//     the mid-limit configuration;
//   - every DOF not between base and tip locked at its mid-limit value (JointBounds::Lock);
//   - seed: the mid-limit configuration (or the caller's chain values in place of the chain's);
//   - options: position and rotation tolerances = eps; with a time cap (max_restarts < 0, the
//     harness's default): time_limit_s = timeout_s and max_restarts = 1000000; with a budget
//     (max_restarts >= 0): max_iterations = kBudgetIterationsPerAttempt (100) and that many
//     restarts, no clock; the restart seed of solve i of a batch is random_seed + i.
// The errors are measured as the harness measures them: with ikopt's FK at the returned chain
// values, in the base frame, |p_BE − p_BT| (m) and the angle of R_BTᵀ R_BE (rad).
//
// The harness (bench/) is not part of the library, so its construction is reproduced here; the
// Python tests check the bit equality against RunBench itself (python/tests/bench_reference.cc).
//
// Thread-safety: a ChainIk is immutable after construction; Solve and SolveMany may run on
// several threads at once (each makes its own solver and workspace).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "skeleton/skeleton.h"
#include "solver/problem.h"
#include "solver/solve_result.h"
#include "solver/solver_options.h"

namespace ikopt::python {

struct ChainIkOptions {
  double timeout_s = 0.005;  ///< cap of one solve (s), with max_restarts < 0
  double eps = 1e-5;         ///< success threshold, m and rad
  int max_restarts = -1;     ///< < 0: the time cap stops a solve; >= 0: a work budget
  std::string solver = "default";
  std::uint64_t random_seed = 0;  ///< restart seed (solve i of a batch: random_seed + i)
};

/// Mirrors bench::kBudgetIterationsPerAttempt (bench/harness.h).
constexpr int kChainBudgetIterationsPerAttempt = 100;

struct ChainSolve {
  SolveResult result;         ///< the solver's result (result.q: full configuration)
  Eigen::VectorXd q_chain;    ///< the chain's joint values, chain order
  double position_error = 0;  ///< m, by the harness's check
  double rotation_error = 0;  ///< rad
};

class ChainIk {
 public:
  /// Throws std::invalid_argument naming "base", "tip", "eps", "timeout", "max_restarts" or
  /// "solver" on a bad argument.
  ChainIk(std::shared_ptr<const Skeleton> skeleton, const std::string& base, const std::string& tip,
          const ChainIkOptions& options);

  const Skeleton& skeleton() const { return *skeleton_; }
  const std::shared_ptr<const Skeleton>& skeleton_ptr() const { return skeleton_; }
  const ChainIkOptions& options() const { return options_; }
  const std::vector<int>& dofs() const { return dofs_; }
  std::vector<std::string> joint_names() const;
  Eigen::VectorXd lower() const;  ///< chain limits (rad or m)
  Eigen::VectorXd upper() const;
  Eigen::VectorXd mid_seed() const;  ///< chain part of the mid-limit configuration
  const Eigen::Isometry3d& base_pose() const { return X_WB_; }  ///< X_WB at mid-limits
  /// Options of the solve with restart seed `random_seed`.
  SolverOptions MakeSolverOptions(std::uint64_t random_seed) const;
  /// The problem of one target X_BT (base frame), seeded with `seed_chain` (chain values) or
  /// the mid-limit configuration. Throws std::invalid_argument on a bad target or seed size.
  Problem MakeProblem(const Eigen::Isometry3d& X_BT,
                      const std::optional<Eigen::VectorXd>& seed_chain) const;
  /// Pose of the tip in the base frame at chain values q_chain (the other DOF at mid-limits).
  Eigen::Isometry3d TipPose(const Eigen::VectorXd& q_chain) const;

  /// One solve (restart seed: random_seed). Never throws once the problem is built.
  ChainSolve Solve(const Eigen::Isometry3d& X_BT, const std::optional<Eigen::VectorXd>& seed_chain,
                   std::uint64_t random_seed) const;
  /// Solves problems (made by MakeProblem for targets[i]) through SolveBatch with restart seeds
  /// random_seed + i and `threads` threads (<= 0: all cores). No Python involved: may
  /// run without the GIL.
  std::vector<ChainSolve> SolveMany(const std::vector<Problem>& problems,
                                    const std::vector<Eigen::Isometry3d>& targets, int threads,
                                    std::uint64_t random_seed) const;
  /// The chain values and harness errors of a full-configuration result for target X_BT.
  ChainSolve Measure(SolveResult result, const Eigen::Isometry3d& X_BT) const;

 private:
  std::shared_ptr<const Skeleton> skeleton_;
  ChainIkOptions options_;
  FrameId base_, tip_;
  std::vector<int> dofs_;
  Eigen::VectorXd q_mid_;
  Eigen::Isometry3d X_WB_;
  Problem locked_;  // bounds with the non-chain DOF locked, no goal
};

}  // namespace ikopt::python
