// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "objectives/posture_goal.h"

#include <stdexcept>

#include "objectives/joint_space_terms.h"

namespace ikopt {

PostureGoal::PostureGoal(const Skeleton& skeleton, const Eigen::VectorXd& rest,
                         const Eigen::VectorXd& stiffness) {
  internal::CompileJointTargets(skeleton, rest, stiffness, "posture.rest", "posture.stiffness",
                                &dofs_, &rest_, &sqrt_k_);
}

PostureGoal PostureGoal::FromNames(const Skeleton& skeleton,
                                   const std::map<std::string, double>& rest,
                                   const std::map<std::string, double>& stiffness,
                                   double default_stiffness) {
  Eigen::VectorXd q_rest = skeleton.MidConfiguration();
  Eigen::VectorXd k = Eigen::VectorXd::Constant(skeleton.num_dofs(), default_stiffness);
  for (const auto& [name, value] : rest) q_rest[skeleton.GetDof(name, "posture.rest")] = value;
  for (const auto& [name, value] : stiffness) {
    k[skeleton.GetDof(name, "posture.stiffness")] = value;
  }
  return PostureGoal(skeleton, q_rest, k);
}

void PostureGoal::Evaluate(const Kinematics& kin, Eigen::Ref<Eigen::VectorXd> r,
                           Eigen::Ref<Eigen::MatrixXd>* J) const {
  internal::EvaluateJointTargets(kin.q(), dofs_, rest_, sqrt_k_, r, J);
}

}  // namespace ikopt
