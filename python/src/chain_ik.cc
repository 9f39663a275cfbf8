// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "chain_ik.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "objectives/pose_goal.h"
#include "skeleton/kinematics.h"
#include "solver/batch.h"
#include "solver/solver.h"
#include "solver/solver_names.h"

namespace ikopt::python {

ChainIk::ChainIk(std::shared_ptr<const Skeleton> skeleton, const std::string& base,
                 const std::string& tip, const ChainIkOptions& options)
    : skeleton_(std::move(skeleton)), options_(options), locked_(skeleton_) {
  const Skeleton& sk = *skeleton_;
  if (!std::isfinite(options.eps) || !(options.eps > 0.0)) {
    throw std::invalid_argument("eps: must be > 0");
  }
  if (options.max_restarts < 0 &&
      (!std::isfinite(options.timeout_s) || !(options.timeout_s > 0.0))) {
    throw std::invalid_argument("timeout: must be > 0");
  }
  const std::vector<std::string> names = SolverNames();
  if (std::find(names.begin(), names.end(), options.solver) == names.end()) {
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
    throw std::invalid_argument("solver: unknown solver '" + options.solver + "' (known: " + list +
                                ")");
  }
  base_ = sk.GetFrame(base, "base");
  tip_ = sk.GetFrame(tip, "tip");
  try {
    dofs_ = sk.DofsBetween(base_, tip_);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("base/tip: " + std::string(e.what()));
  }
  if (dofs_.empty()) {
    throw std::invalid_argument("base/tip: no DOF between '" + base + "' and '" + tip + "'");
  }
  q_mid_ = sk.MidConfiguration();
  Kinematics kin(sk);
  kin.Update(q_mid_);
  X_WB_ = kin.FramePose(base_);
  for (int i = 0; i < sk.num_dofs(); ++i) {
    if (std::find(dofs_.begin(), dofs_.end(), i) == dofs_.end()) {
      locked_.bounds().Lock(sk, sk.dof_name(i), q_mid_[i]);
    }
  }
  locked_.set_seed(q_mid_);
}

std::vector<std::string> ChainIk::joint_names() const {
  std::vector<std::string> names;
  for (int i : dofs_) names.push_back(skeleton_->dof_name(i));
  return names;
}

Eigen::VectorXd ChainIk::lower() const {
  Eigen::VectorXd v(dofs_.size());
  for (size_t k = 0; k < dofs_.size(); ++k) v[k] = skeleton_->lower_limits()[dofs_[k]];
  return v;
}

Eigen::VectorXd ChainIk::upper() const {
  Eigen::VectorXd v(dofs_.size());
  for (size_t k = 0; k < dofs_.size(); ++k) v[k] = skeleton_->upper_limits()[dofs_[k]];
  return v;
}

Eigen::VectorXd ChainIk::mid_seed() const {
  Eigen::VectorXd v(dofs_.size());
  for (size_t k = 0; k < dofs_.size(); ++k) v[k] = q_mid_[dofs_[k]];
  return v;
}

SolverOptions ChainIk::MakeSolverOptions(std::uint64_t random_seed) const {
  SolverOptions so;
  so.position_tolerance = options_.eps;
  so.rotation_tolerance = options_.eps;
  if (options_.max_restarts >= 0) {
    so.max_iterations = kChainBudgetIterationsPerAttempt;
    so.max_restarts = options_.max_restarts;
  } else {
    so.time_limit_s = options_.timeout_s;
    so.max_restarts = 1000000;  // the time cap is the limit, as in TRAC-IK's protocol
  }
  so.seed = random_seed;
  return so;
}

Problem ChainIk::MakeProblem(const Eigen::Isometry3d& X_BT,
                             const std::optional<Eigen::VectorXd>& seed_chain) const {
  Problem problem = locked_;
  problem.AddGoal(std::make_shared<PoseGoal>(*skeleton_, tip_, X_WB_ * X_BT), 1.0, "tip");
  if (seed_chain) {
    if (seed_chain->size() != static_cast<Eigen::Index>(dofs_.size())) {
      throw std::invalid_argument("seed: expected " + std::to_string(dofs_.size()) +
                                  " chain values, got " + std::to_string(seed_chain->size()));
    }
    Eigen::VectorXd q = q_mid_;
    for (size_t k = 0; k < dofs_.size(); ++k) q[dofs_[k]] = (*seed_chain)[k];
    problem.set_seed(q);
  }
  return problem;
}

Eigen::Isometry3d ChainIk::TipPose(const Eigen::VectorXd& q_chain) const {
  Eigen::VectorXd q = q_mid_;
  for (size_t k = 0; k < dofs_.size(); ++k) q[dofs_[k]] = q_chain[k];
  Kinematics kin(*skeleton_);
  kin.Update(q);
  return X_WB_.inverse() * kin.FramePose(tip_);
}

ChainSolve ChainIk::Measure(SolveResult result, const Eigen::Isometry3d& X_BT) const {
  ChainSolve out;
  const int n = static_cast<int>(dofs_.size());
  out.q_chain.resize(n);
  for (int k = 0; k < n; ++k) out.q_chain[k] = result.q[dofs_[k]];
  // As bench/harness.cc's Errors().
  const Eigen::Isometry3d X_BE = TipPose(out.q_chain);
  out.position_error = (X_BE.translation() - X_BT.translation()).norm();
  out.rotation_error = Eigen::AngleAxisd(X_BT.linear().transpose() * X_BE.linear()).angle();
  out.result = std::move(result);
  return out;
}

ChainSolve ChainIk::Solve(const Eigen::Isometry3d& X_BT,
                          const std::optional<Eigen::VectorXd>& seed_chain,
                          std::uint64_t random_seed) const {
  const Problem problem = MakeProblem(X_BT, seed_chain);
  std::unique_ptr<Solver> solver = MakeSolver(options_.solver);
  return Measure(solver->Solve(problem, MakeSolverOptions(random_seed)), X_BT);
}

std::vector<ChainSolve> ChainIk::SolveMany(const std::vector<Problem>& problems,
                                           const std::vector<Eigen::Isometry3d>& targets,
                                           int threads, std::uint64_t random_seed) const {
  std::vector<SolveResult> results =
      SolveBatch(problems, MakeSolverOptions(random_seed), options_.solver, threads);
  std::vector<ChainSolve> out;
  out.reserve(results.size());
  for (size_t i = 0; i < results.size(); ++i) {
    out.push_back(Measure(std::move(results[i]), targets[i]));
  }
  return out;
}

}  // namespace ikopt::python
