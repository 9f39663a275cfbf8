// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "objectives/smoothness_goal.h"

#include "objectives/joint_space_terms.h"

namespace ikopt {

SmoothnessGoal::SmoothnessGoal(const Skeleton& skeleton, const Eigen::VectorXd& previous,
                               const Eigen::VectorXd& stiffness) {
  internal::CompileJointTargets(skeleton, previous, stiffness, "smoothness.previous",
                                "smoothness.stiffness", &dofs_, &previous_, &sqrt_k_);
}

SmoothnessGoal::SmoothnessGoal(const Skeleton& skeleton, const Eigen::VectorXd& previous,
                               double stiffness)
    : SmoothnessGoal(skeleton, previous,
                     Eigen::VectorXd::Constant(skeleton.num_dofs(), stiffness)) {}

void SmoothnessGoal::Evaluate(const Kinematics& kin, Eigen::Ref<Eigen::VectorXd> r,
                              Eigen::Ref<Eigen::MatrixXd>* J) const {
  internal::EvaluateJointTargets(kin.q(), dofs_, previous_, sqrt_k_, r, J);
}

}  // namespace ikopt
