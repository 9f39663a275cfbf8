// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Internal helpers shared by the joint-space goals (posture, smoothness): validation of a
// reference configuration and per-DOF stiffnesses, and the residual r_i = √k_i (θ_i − ref_i).
// Not a public concept: included only by objectives/*.cc.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "skeleton/skeleton.h"

namespace ikopt::internal {

/// Checks sizes, finiteness and k ≥ 0 (throws std::invalid_argument naming `ref_field` or
/// `k_field`), and fills the DOF list (k_i > 0), references and √k_i. Throws if every k_i is 0.
void CompileJointTargets(const Skeleton& skeleton, const Eigen::VectorXd& ref,
                         const Eigen::VectorXd& stiffness, const std::string& ref_field,
                         const std::string& k_field, std::vector<int>* dofs,
                         std::vector<double>* refs, std::vector<double>* sqrt_k);

/// r_i = √k_i (θ[dofs_i] − refs_i); J(i, dofs_i) += √k_i.
void EvaluateJointTargets(const Eigen::VectorXd& q, const std::vector<int>& dofs,
                          const std::vector<double>& refs, const std::vector<double>& sqrt_k,
                          Eigen::Ref<Eigen::VectorXd> r, Eigen::Ref<Eigen::MatrixXd>* J);

}  // namespace ikopt::internal
