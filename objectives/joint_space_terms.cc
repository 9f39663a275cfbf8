// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "objectives/joint_space_terms.h"

#include <cmath>
#include <stdexcept>

namespace ikopt::internal {

void CompileJointTargets(const Skeleton& skeleton, const Eigen::VectorXd& ref,
                         const Eigen::VectorXd& stiffness, const std::string& ref_field,
                         const std::string& k_field, std::vector<int>* dofs,
                         std::vector<double>* refs, std::vector<double>* sqrt_k) {
  const int n = skeleton.num_dofs();
  if (ref.size() != n) {
    throw std::invalid_argument(ref_field + ": " + std::to_string(ref.size()) +
                                " values for a skeleton with " + std::to_string(n) + " DOF");
  }
  if (stiffness.size() != n) {
    throw std::invalid_argument(k_field + ": " + std::to_string(stiffness.size()) +
                                " values for a skeleton with " + std::to_string(n) + " DOF");
  }
  dofs->clear();
  refs->clear();
  sqrt_k->clear();
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(ref[i])) {
      throw std::invalid_argument(ref_field + "['" + skeleton.dof_name(i) + "']: not finite");
    }
    if (!std::isfinite(stiffness[i]) || stiffness[i] < 0.0) {
      throw std::invalid_argument(k_field + "['" + skeleton.dof_name(i) +
                                  "']: must be finite and >= 0");
    }
    if (stiffness[i] > 0.0) {
      dofs->push_back(i);
      refs->push_back(ref[i]);
      sqrt_k->push_back(std::sqrt(stiffness[i]));
    }
  }
  if (dofs->empty()) throw std::invalid_argument(k_field + ": every stiffness is zero");
}

void EvaluateJointTargets(const Eigen::VectorXd& q, const std::vector<int>& dofs,
                          const std::vector<double>& refs, const std::vector<double>& sqrt_k,
                          Eigen::Ref<Eigen::VectorXd> r, Eigen::Ref<Eigen::MatrixXd>* J) {
  for (size_t i = 0; i < dofs.size(); ++i) {
    r[i] = sqrt_k[i] * (q[dofs[i]] - refs[i]);
    if (J) (*J)(i, dofs[i]) += sqrt_k[i];
  }
}

}  // namespace ikopt::internal
