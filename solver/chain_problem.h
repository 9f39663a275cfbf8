// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// ChainProblem: "put the tip of the chain base -> tip at the pose X_BT, given in the base
// frame", posed as ikopt's solvers get it in `ikopt bench` (bench/harness.h, TRAC-IK's protocol)
// and in ikopt.ChainIK (python/): one construction, so that both give bit-identical answers.
//
// The problem (MakeProblem):
//   - term 0: a PoseGoal on the tip frame (PoseGoal's default length scale), weight 1, named
//     "tip", target X_WT = X_WB · X_BT in the world frame, X_WB the pose of the base frame at
//     the mid-limit configuration;
//   - every DOF not between base and tip locked at its mid-limit value (JointBounds::Lock, in
//     DOF order), so X_WB never moves;
//   - seed: the mid-limit configuration;
//   - with posture_weight > 0 (`ikopt bench --posture W`), term 1: a PostureGoal toward the
//     mid-limit configuration with stiffness W on the chain DOF (0 elsewhere), named "posture".
// The options (ChainSolverOptions): position and rotation tolerances = eps; with a time cap
// (max_restarts < 0): time_limit_s = timeout_s and restarts until the cap; with a budget
// (max_restarts >= 0): kChainBudgetIterationsPerAttempt iterations per attempt and that many
// restarts, no clock.
// The errors (Errors): measured by ikopt's FK at the returned chain values, in the base frame:
// |p_BE − p_BT| (m) and the angle of R_BTᵀ R_BE (rad), whatever the solver claims.
//
// Thread-safety: a ChainProblem is immutable; its methods may run on several threads at once
// (each with its own Kinematics workspace and Problem).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "skeleton/ids.h"
#include "skeleton/kinematics.h"
#include "skeleton/skeleton.h"
#include "solver/problem.h"
#include "solver/solver_options.h"

namespace ikopt {

/// Iterations of one attempt under a restart budget (ChainSolverOptions, max_restarts >= 0).
constexpr int kChainBudgetIterationsPerAttempt = 100;

/// The pose errors of a chain's tip against its target, both in the base frame.
struct ChainErrors {
  double position = 0.0;  ///< |p_BE − p_BT|, m
  double rotation = 0.0;  ///< angle of R_BTᵀ R_BE, rad, in [0, π]
};

class ChainProblem {
 public:
  /// The chain base -> tip of `skeleton` (non-null). posture_weight >= 0 (see above).
  /// @throws std::invalid_argument "<field>: ..." when `base` is not an ancestor of `tip` or
  /// no DOF lies between them (field: how the caller names the two frames, e.g. "--base/--tip").
  ChainProblem(std::shared_ptr<const Skeleton> skeleton, FrameId base, FrameId tip,
               double posture_weight = 0.0, const std::string& field = "base/tip");

  const Skeleton& skeleton() const { return *skeleton_; }
  const std::shared_ptr<const Skeleton>& skeleton_ptr() const { return skeleton_; }
  FrameId base() const { return base_; }
  FrameId tip() const { return tip_; }
  /// The chain's DOF: indices into the skeleton's q, ascending (= chain order).
  const std::vector<int>& dofs() const { return dofs_; }
  int num_dofs() const { return static_cast<int>(dofs_.size()); }
  /// The full mid-limit configuration (the seed; the locked DOF's values).
  const Eigen::VectorXd& q_mid() const { return q_mid_; }
  /// X_WB: the pose of the base frame in the world at q_mid (fixed: everything above it is
  /// locked).
  const Eigen::Isometry3d& X_WB() const { return X_WB_; }

  /// The problem of target X_BT (base frame), seeded at q_mid.
  Problem MakeProblem(const Eigen::Isometry3d& X_BT) const;
  /// Points term 0 of a problem made by MakeProblem at the new target X_BT; nothing else
  /// changes (the seed neither). Cheaper than MakeProblem: one PoseGoal is built.
  void SetTarget(const Eigen::Isometry3d& X_BT, Problem* problem) const;

  /// The full configuration with chain values q_chain (size num_dofs()), the rest at q_mid.
  Eigen::VectorXd Full(const Eigen::VectorXd& q_chain) const;
  /// As Full, written into *q (resized to the skeleton's num_dofs when needed).
  void Full(const Eigen::VectorXd& q_chain, Eigen::VectorXd* q) const;
  /// The chain values of a full configuration q (chain order).
  Eigen::VectorXd ChainValues(const Eigen::VectorXd& q) const;

  /// X_BE: the pose of the tip in the base frame at chain values q_chain (the rest at q_mid),
  /// computed with the workspace *kin (of this skeleton).
  Eigen::Isometry3d TipPose(const Eigen::VectorXd& q_chain, Kinematics* kin) const;
  /// The errors of the tip at chain values q_chain against X_BT, by TipPose.
  ChainErrors Errors(const Eigen::VectorXd& q_chain, const Eigen::Isometry3d& X_BT,
                     Kinematics* kin) const;

 private:
  std::shared_ptr<const Skeleton> skeleton_;
  FrameId base_, tip_;
  double posture_weight_;
  std::vector<int> dofs_;
  Eigen::VectorXd q_mid_;
  Eigen::Isometry3d X_WB_;
};

/// The options of a chain solve with restart seed `seed`: tolerances eps (m, rad); with
/// max_restarts < 0 a wall-clock cap of timeout_s seconds and restarts until it; with
/// max_restarts >= 0 that many restarts of kChainBudgetIterationsPerAttempt iterations, no clock.
SolverOptions ChainSolverOptions(double eps, double timeout_s, int max_restarts,
                                 std::uint64_t seed);

}  // namespace ikopt
