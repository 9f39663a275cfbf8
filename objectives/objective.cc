// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "objectives/objective.h"

namespace ikopt {

void EvaluateObjective(const Objective& objective, const Kinematics& kin, Eigen::VectorXd* r,
                       Eigen::MatrixXd* J) {
  const int m = objective.num_residuals();
  r->resize(m);
  if (J == nullptr) {
    objective.Evaluate(kin, *r, nullptr);
    return;
  }
  J->setZero(m, kin.skeleton().num_dofs());
  Eigen::Ref<Eigen::MatrixXd> Jr(*J);
  objective.Evaluate(kin, *r, &Jr);
}

}  // namespace ikopt
