// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "solver/problem.h"

#include <cmath>
#include <stdexcept>

namespace ikopt {
namespace {

const Skeleton& NonNull(const std::shared_ptr<const Skeleton>& s) {
  if (!s) throw std::invalid_argument("problem.skeleton: null");
  return *s;
}

}  // namespace

Problem::Problem(std::shared_ptr<const Skeleton> skeleton)
    : skeleton_(std::move(skeleton)),
      bounds_(NonNull(skeleton_)),
      seed_(skeleton_->MidConfiguration()) {}

Term& Problem::AddGoal(ObjectivePtr objective, double weight, const std::string& name) {
  const std::string label = name.empty() ? "goal #" + std::to_string(terms_.size()) : name;
  if (!objective) throw std::invalid_argument(label + ".objective: null");
  if (!std::isfinite(weight) || weight < 0.0) {
    throw std::invalid_argument(label + ".weight: must be finite and >= 0");
  }
  Term t;
  t.objective = std::move(objective);
  t.weight = weight;
  t.name = name.empty() ? t.objective->type() + "#" + std::to_string(terms_.size()) : name;
  terms_.push_back(std::move(t));
  return terms_.back();
}

Term& Problem::AddHardGoal(ObjectivePtr objective, double tolerance, const std::string& name) {
  Term& t = AddGoal(std::move(objective), 1.0, name);
  if (!std::isfinite(tolerance) || tolerance < 0.0) {
    terms_.pop_back();
    throw std::invalid_argument((name.empty() ? "hard goal" : name) +
                                ".tolerance: must be finite and >= 0");
  }
  t.hard = true;
  t.hard_tolerance = tolerance;
  return t;
}

int Problem::num_soft_residuals() const {
  int m = 0;
  for (const Term& t : terms_) {
    if (!t.hard) m += t.objective->num_residuals();
  }
  return m;
}

}  // namespace ikopt
