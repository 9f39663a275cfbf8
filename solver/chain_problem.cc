// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "solver/chain_problem.h"

#include <algorithm>
#include <stdexcept>

#include "objectives/pose_goal.h"
#include "objectives/posture_goal.h"

namespace ikopt {

ChainProblem::ChainProblem(std::shared_ptr<const Skeleton> skeleton, FrameId base, FrameId tip,
                           double posture_weight, const std::string& field)
    : skeleton_(std::move(skeleton)), base_(base), tip_(tip), posture_weight_(posture_weight) {
  const Skeleton& sk = *skeleton_;
  try {
    dofs_ = sk.DofsBetween(base_, tip_);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(field + ": " + e.what());
  }
  if (dofs_.empty()) {
    throw std::invalid_argument(field + ": no DOF between '" + sk.frame(base_).name + "' and '" +
                                sk.frame(tip_).name + "'");
  }
  q_mid_ = sk.MidConfiguration();
  Kinematics kin(sk);
  kin.Update(q_mid_);
  X_WB_ = kin.FramePose(base_);
}

Problem ChainProblem::MakeProblem(const Eigen::Isometry3d& X_BT) const {
  const Skeleton& sk = *skeleton_;
  Problem problem(skeleton_);
  for (int i = 0; i < sk.num_dofs(); ++i) {
    if (!std::binary_search(dofs_.begin(), dofs_.end(), i)) {
      problem.bounds().Lock(sk, sk.dof_name(i), q_mid_[i]);
    }
  }
  problem.AddGoal(std::make_shared<PoseGoal>(sk, tip_, X_WB_ * X_BT), 1.0, "tip");
  problem.set_seed(q_mid_);
  if (posture_weight_ > 0.0) {
    Eigen::VectorXd k = Eigen::VectorXd::Zero(sk.num_dofs());
    for (int d : dofs_) k[d] = posture_weight_;
    problem.AddGoal(std::make_shared<PostureGoal>(sk, q_mid_, k), 1.0, "posture");
  }
  return problem;
}

void ChainProblem::SetTarget(const Eigen::Isometry3d& X_BT, Problem* problem) const {
  problem->mutable_terms()[0].objective =
      std::make_shared<PoseGoal>(*skeleton_, tip_, X_WB_ * X_BT);
}

void ChainProblem::Full(const Eigen::VectorXd& q_chain, Eigen::VectorXd* q) const {
  *q = q_mid_;
  for (size_t k = 0; k < dofs_.size(); ++k) (*q)[dofs_[k]] = q_chain[k];
}

Eigen::VectorXd ChainProblem::Full(const Eigen::VectorXd& q_chain) const {
  Eigen::VectorXd q;
  Full(q_chain, &q);
  return q;
}

Eigen::VectorXd ChainProblem::ChainValues(const Eigen::VectorXd& q) const {
  Eigen::VectorXd v(dofs_.size());
  for (size_t k = 0; k < dofs_.size(); ++k) v[k] = q[dofs_[k]];
  return v;
}

Eigen::Isometry3d ChainProblem::TipPose(const Eigen::VectorXd& q_chain, Kinematics* kin) const {
  Eigen::VectorXd q = q_mid_;
  for (size_t k = 0; k < dofs_.size(); ++k) q[dofs_[k]] = q_chain[k];
  kin->Update(q);
  return X_WB_.inverse() * kin->FramePose(tip_);
}

ChainErrors ChainProblem::Errors(const Eigen::VectorXd& q_chain, const Eigen::Isometry3d& X_BT,
                                 Kinematics* kin) const {
  const Eigen::Isometry3d X_BE = TipPose(q_chain, kin);
  ChainErrors e;
  e.position = (X_BE.translation() - X_BT.translation()).norm();
  e.rotation = Eigen::AngleAxisd(X_BT.linear().transpose() * X_BE.linear()).angle();
  return e;
}

SolverOptions ChainSolverOptions(double eps, double timeout_s, int max_restarts,
                                 std::uint64_t seed) {
  SolverOptions so;
  so.position_tolerance = eps;
  so.rotation_tolerance = eps;
  if (max_restarts >= 0) {
    so.max_iterations = kChainBudgetIterationsPerAttempt;
    so.max_restarts = max_restarts;
  } else {
    so.time_limit_s = timeout_s;
    so.max_restarts = 1000000;  // the time cap is the limit, as in TRAC-IK's protocol
  }
  so.seed = seed;
  return so;
}

}  // namespace ikopt
