// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Orocos KDL's position IK solvers, side by side with ikopt in the bench harness (bench/ only:
// KDL never enters the library).
//
// The KDL chain is built from the same URDF through urdfdom directly (not through ikopt's
// loader): each movable joint becomes a KDL::Joint at its URDF origin with its axis in the
// parent frame, fixed joints KDL::Joint::None. The solvers:
//
//   "kdl-nr-jl"  ChainIkSolverPos_NR_JL (Newton–Raphson on ChainIkSolverVel_pinv, CLAMPING to
//                the joint limits after every step), iterated until KDL's own convergence test
//                or the time cap.
//   "kdl-lma"    ChainIkSolverPos_LMA (Levenberg–Marquardt, unit task-space weights, NO joint
//                limits), until convergence, a stall (KDL's "gradient/increment too small"
//                codes) or the time cap.
//   "kdl-rr"     NR_JL with random restarts until the time cap, as TRAC-IK's paper defines
//                KDL-RR: when the Newton iteration is stuck (the clamped step |Δq|∞ < 1e-7, or
//                the error has not dropped by 1% in 20 iterations), restart from a uniformly
//                random configuration within the limits (seeded std::mt19937_64).
//
// KDL's convergence test is per twist component (|Δp_i| < ε, |Δθ_i| < ε) for NR_JL and on the
// 6-vector norm for LMA; the harness passes ε/2 so that an answer KDL calls converged also
// passes the strict test (|Δp| < ε and |Δθ| < ε, norms), which the harness then checks itself
// with an independent FK. The time cap is checked after every NR iteration (NR_JL is called
// with maxiter = 1, which continues from its last answer exactly) and every 10 LMA iterations.
// An iteration budget (max_iterations > 0) replaces the time cap where results must not depend
// on the machine's speed (tests): the same checks then count iterations (NR steps, including
// those after a restart; LMA's in its calls of 10) instead of reading the clock.
// Answers are returned as KDL leaves them: LMA's may lie outside the joint limits.
//
// Thread-safety: a KdlSolver is used by one thread at a time.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/expected.h"

namespace ikopt::bench {

/// The KDL solver kinds, by command-line name.
enum class KdlMethod { kNrJl, kLma, kNrJlRestarts };

/// "kdl-nr-jl", "kdl-lma", "kdl-rr".
const char* KdlMethodName(KdlMethod method);
/// Every KDL solver name, in the order `--solvers all` runs them.
std::vector<std::string> KdlSolverNames();
/// True if `name` is a KDL solver name; sets *method if non-null.
bool ParseKdlMethod(const std::string& name, KdlMethod* method);

/// A KDL chain from `base` to `tip`, with the URDF's limits of its movable joints.
class KdlChainModel {
 public:
  /// Parses URDF text (`source` names it in errors) and builds the chain. Errors name the
  /// source and the link at fault (unknown base/tip, base not above tip, unparsable URDF).
  static Expected<KdlChainModel> FromUrdf(const std::string& urdf_xml, const std::string& source,
                                          const std::string& base, const std::string& tip);
  ~KdlChainModel();
  KdlChainModel(KdlChainModel&&) noexcept;
  KdlChainModel& operator=(KdlChainModel&&) noexcept;

  /// Movable joints in chain order (base to tip).
  const std::vector<std::string>& joint_names() const;
  int num_joints() const;
  /// URDF limits (rad or m), ±infinity for continuous joints.
  const Eigen::VectorXd& lower() const;
  const Eigen::VectorXd& upper() const;
  /// Forward kinematics of the tip in the base frame, by KDL (ChainFkSolverPos_recursive).
  Eigen::Isometry3d Fk(const Eigen::VectorXd& q) const;

  struct Impl;
  const Impl& impl() const { return *impl_; }

 private:
  KdlChainModel();
  std::unique_ptr<Impl> impl_;
};

/// One KDL position-IK solver with a time cap or an iteration budget. The model must outlive
/// the solver.
class KdlSolver {
 public:
  /// eps: strict success threshold (m and rad; KDL gets eps/2, see the file comment);
  /// timeout_s > 0: cap of one Solve; max_iterations > 0: the iteration budget of one Solve in
  /// place of the cap (0: the cap). Throws std::invalid_argument naming "eps", "timeout" or
  /// "max_iterations".
  KdlSolver(const KdlChainModel& model, KdlMethod method, double eps, double timeout_s,
            std::uint64_t seed = 0, int max_iterations = 0);
  ~KdlSolver();

  std::string name() const { return KdlMethodName(method_); }
  /// Solves for the tip pose X_BT (in the base frame) from q_seed (chain order). Returns KDL's
  /// answer as it is (the last iterate if it did not converge). Never throws.
  Eigen::VectorXd Solve(const Eigen::Isometry3d& X_BT, const Eigen::VectorXd& q_seed);
  /// KDL's own verdict on the last Solve (its return code was E_NOERROR).
  bool last_converged() const { return last_converged_; }
  /// Random restarts made by the last Solve (kdl-rr only).
  int last_restarts() const { return last_restarts_; }

 private:
  struct State;
  const KdlChainModel* model_;
  KdlMethod method_;
  double eps_, timeout_s_;
  int max_iterations_;
  std::unique_ptr<State> state_;
  bool last_converged_ = false;
  int last_restarts_ = 0;
};

}  // namespace ikopt::bench
