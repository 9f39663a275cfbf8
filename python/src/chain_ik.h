// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// ChainIk: one chain base -> tip of a skeleton, solved for a tip pose given in the base frame,
// TRAC-IK style (what tracikpy offers). The problem, the options and the error measure are
// ChainProblem's and ChainSolverOptions' (solver/chain_problem.h), the very code `ikopt bench`
// runs (bench/harness.cc), so the answers are bit-identical to the harness's for the same
// target, seed and options (python/tests/bench_reference.cc prints RunBench's for the tests).
// The restart seed of solve i of a batch is random_seed + i, as the harness's trial i.
//
// Cost per call: a solve takes a Workspace (a Solver, a Problem made once by
// ChainProblem::MakeProblem and re-targeted by SetTarget, a Kinematics for the error check)
// from a pool, so that no solver, problem or FK workspace is built per call; a Solve does not
// depend on earlier solves of the same workspace (solver/batch.h), so reuse changes no bit.
// A batch runs SetTarget, Solve and the error check of item i on the worker threads
// (RunBatch, solver/batch.h), one workspace per worker, and writes the answers straight into
// the caller's arrays: nothing but the input checks and the array allocation is serial.
//
// Thread-safety: a ChainIk is immutable after construction but for its workspace pool, which
// a mutex guards; Solve and SolveMany may run on several threads at once.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "skeleton/kinematics.h"
#include "skeleton/skeleton.h"
#include "solver/chain_problem.h"
#include "solver/problem.h"
#include "solver/solve_result.h"
#include "solver/solver.h"
#include "solver/solver_options.h"

namespace ikopt::python {

struct ChainIkOptions {
  double timeout_s = 0.005;  ///< cap of one solve (s), with max_restarts < 0
  double eps = 1e-5;         ///< success threshold, m and rad
  int max_restarts = -1;     ///< < 0: the time cap stops a solve; >= 0: a work budget
  std::string solver = "default";
  std::uint64_t random_seed = 0;  ///< restart seed (solve i of a batch: random_seed + i)
};

struct ChainSolve {
  SolveResult result;         ///< the solver's result (result.q: full configuration)
  Eigen::VectorXd q_chain;    ///< the chain's joint values, chain order
  double position_error = 0;  ///< m, by the harness's check
  double rotation_error = 0;  ///< rad
};

/// Where SolveMany writes answer i (every pointer non-null, arrays of N entries, q of N × n
/// row-major).
struct ChainBatchOut {
  double* q = nullptr;
  double* position_error = nullptr;
  double* rotation_error = nullptr;
  double* time_s = nullptr;
  bool* converged = nullptr;
  int* iterations = nullptr;
  int* restarts = nullptr;
  SolveStatus* status = nullptr;
};

class ChainIk {
 public:
  /// Throws std::invalid_argument naming "base", "tip", "eps", "timeout", "max_restarts" or
  /// "solver" on a bad argument.
  ChainIk(std::shared_ptr<const Skeleton> skeleton, const std::string& base, const std::string& tip,
          const ChainIkOptions& options);

  const ChainProblem& chain() const { return chain_; }
  const Skeleton& skeleton() const { return chain_.skeleton(); }
  const std::shared_ptr<const Skeleton>& skeleton_ptr() const { return chain_.skeleton_ptr(); }
  const ChainIkOptions& options() const { return options_; }
  const std::vector<int>& dofs() const { return chain_.dofs(); }
  int num_dofs() const { return chain_.num_dofs(); }
  std::vector<std::string> joint_names() const;
  Eigen::VectorXd lower() const;  ///< chain limits (rad or m)
  Eigen::VectorXd upper() const;
  Eigen::VectorXd mid_seed() const;  ///< chain part of the mid-limit configuration
  const Eigen::Isometry3d& base_pose() const { return chain_.X_WB(); }  ///< X_WB at mid-limits
  /// Options of the solve with restart seed `random_seed`.
  SolverOptions MakeSolverOptions(std::uint64_t random_seed) const;
  /// Pose of the tip in the base frame at chain values q_chain (the other DOF at mid-limits).
  Eigen::Isometry3d TipPose(const Eigen::VectorXd& q_chain) const;

  /// One solve of target X_BT (base frame) from `seed_chain` (chain values, size num_dofs();
  /// nullptr: mid-limits), restart seed random_seed. Never throws (bad input is checked by
  /// the caller); needs no GIL.
  ChainSolve Solve(const Eigen::Isometry3d& X_BT, const Eigen::VectorXd* seed_chain,
                   std::uint64_t random_seed) const;
  /// Solves targets[i] from seed row i of `seeds` (N × n, row-major) or from the one seed
  /// `seed` (n) or, both null, from mid-limits, with restart seed random_seed + i, on
  /// `threads` threads (<= 0: all cores), writing answer i into `out`. Never throws; needs no
  /// GIL (the output arrays must stay alive).
  void SolveMany(const std::vector<Eigen::Isometry3d>& targets, const double* seeds,
                 const Eigen::VectorXd* seed, int threads, std::uint64_t random_seed,
                 const ChainBatchOut& out) const;

 private:
  struct Workspace {
    explicit Workspace(const ChainIk& ik);
    std::unique_ptr<Solver> solver;
    Problem problem;  // chain_.MakeProblem's; term 0 re-targeted, the seed set, per solve
    Kinematics kin;   // the error check's FK
    Eigen::VectorXd q_seed, q_chain;
  };
  // A workspace from the pool (a new one if it is empty), and back.
  std::unique_ptr<Workspace> Acquire() const;
  void Release(std::unique_ptr<Workspace> ws) const;
  // Sets up ws for target X_BT and seed (nullptr: mid-limits), solves, measures.
  SolveResult SolveIn(Workspace* ws, const Eigen::Isometry3d& X_BT, const double* seed_chain,
                      std::uint64_t random_seed, double* position_error,
                      double* rotation_error) const;

  ChainIkOptions options_;
  ChainProblem chain_;
  mutable std::mutex pool_mutex_;
  mutable std::vector<std::unique_ptr<Workspace>> pool_;
};

}  // namespace ikopt::python
