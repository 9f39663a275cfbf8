// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "solver/local_solver.h"

namespace ikopt {

LocalOutcome FailedAttempt(const Eigen::VectorXd& x0, const std::string& message) {
  LocalOutcome out;
  out.x = x0;
  out.stop = LocalOutcome::Stop::kNumerical;
  out.message = message;
  return out;
}

LocalOutcome OutcomeAtStartPoint(ProblemEvaluator& ev, const Eigen::VectorXd& x,
                                 const std::string& solver) {
  LocalOutcome out;
  out.x = x;
  Eigen::VectorXd r;
  if (!ev.Evaluate(x, &r, nullptr)) {
    out.stop = LocalOutcome::Stop::kNumerical;
    out.message = solver + ": non-finite residual at the start point";
  } else {
    out.stop = ev.GoalsMet(r) ? LocalOutcome::Stop::kGoalsMet : LocalOutcome::Stop::kStationary;
  }
  return out;
}

}  // namespace ikopt
