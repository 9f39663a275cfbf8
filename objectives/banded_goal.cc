// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "objectives/banded_goal.h"

#include <cmath>
#include <stdexcept>

namespace ikopt {
namespace {

const ObjectivePtr& NonNull(const ObjectivePtr& p) {
  if (!p) throw std::invalid_argument("banded.goal: null");
  return p;
}

Eigen::VectorXd CheckBand(const ObjectivePtr& inner, const Eigen::VectorXd& band) {
  if (band.size() != NonNull(inner)->num_residuals()) {
    throw std::invalid_argument("banded.band: " + std::to_string(band.size()) +
                                " values for a goal with " +
                                std::to_string(inner->num_residuals()) + " residuals");
  }
  for (int i = 0; i < band.size(); ++i) {
    if (!(band[i] >= 0.0)) {
      throw std::invalid_argument("banded.band[" + std::to_string(i) + "]: must be >= 0");
    }
  }
  return band;
}

}  // namespace

BandedGoal::BandedGoal(ObjectivePtr inner, const Eigen::VectorXd& lower,
                       const Eigen::VectorXd& upper)
    : inner_(std::move(inner)), lower_(lower), upper_(upper) {
  const int m = NonNull(inner_)->num_residuals();
  if (lower.size() != m) {
    throw std::invalid_argument("banded.lower: " + std::to_string(lower.size()) +
                                " values for a goal with " + std::to_string(m) + " residuals");
  }
  if (upper.size() != m) {
    throw std::invalid_argument("banded.upper: " + std::to_string(upper.size()) +
                                " values for a goal with " + std::to_string(m) + " residuals");
  }
  for (int i = 0; i < m; ++i) {
    const std::string at = "[" + std::to_string(i) + "]";
    if (std::isnan(lower[i])) throw std::invalid_argument("banded.lower" + at + ": NaN");
    if (std::isnan(upper[i])) throw std::invalid_argument("banded.upper" + at + ": NaN");
    if (lower[i] > upper[i]) {
      throw std::invalid_argument("banded.upper" + at + ": " + std::to_string(upper[i]) +
                                  " < lower " + std::to_string(lower[i]));
    }
  }
}

BandedGoal::BandedGoal(ObjectivePtr inner, const Eigen::VectorXd& band)
    : BandedGoal(inner, -CheckBand(inner, band), CheckBand(inner, band)) {}

void BandedGoal::Evaluate(const Kinematics& kin, Eigen::Ref<Eigen::VectorXd> r,
                          Eigen::Ref<Eigen::MatrixXd>* J) const {
  // The inner goal writes r_in and adds its Jacobian into the caller's zeroed block.
  inner_->Evaluate(kin, r, J);
  for (int i = 0; i < r.size(); ++i) {
    const double v = r[i];
    if (v > upper_[i]) {
      r[i] = v - upper_[i];
    } else if (v < lower_[i]) {
      r[i] = v - lower_[i];
    } else {
      r[i] = 0.0;
      if (J && lower_[i] != upper_[i]) J->row(i).setZero();
    }
  }
}

GoalError BandedGoal::ErrorOf(const Eigen::Ref<const Eigen::VectorXd>& r) const {
  return inner_->ErrorOf(r);
}

}  // namespace ikopt
