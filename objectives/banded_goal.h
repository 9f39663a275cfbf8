// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// BandedGoal: tolerance bands on any goal. Wraps an inner goal with residual r_in ∈ R^m and
// accepts every value of component i within [lower_i, upper_i] (units of that component):
//   r_i = r_in,i − clamp(r_in,i, lower_i, upper_i)      (zero inside, continuous outside)
//   J_i = ∂r_in,i/∂θ outside the band, 0 inside (row i zeroed).
// Bands may be one-sided (lower_i = −∞ or upper_i = +∞) and need not contain 0, but
// lower_i ≤ upper_i. A band [0, 0] leaves component i as it was. Documented kinks: the band
// edges r_in,i = lower_i and r_in,i = upper_i (continuous residual, derivative jumps).
// Use: a position goal with ±2 cm in x and y but exact height; an orientation goal with ±10°
// of yaw (band on the log vector's z component).
//
// ErrorOf passes the excess r (not r_in) to the inner goal's ErrorOf, so a banded position
// goal reports its error in metres beyond the band. is_preference() is the inner goal's.
//
// Thread-safety: immutable (holds a shared_ptr to an immutable inner goal).
#pragma once

#include <vector>

#include "objectives/objective.h"

namespace ikopt {

class BandedGoal final : public Objective {
 public:
  /// Throws std::invalid_argument naming the field: "banded.goal" (null), "banded.lower" /
  /// "banded.upper" (size differs from the inner goal's num_residuals(), NaN),
  /// "banded.upper" (lower_i > upper_i).
  BandedGoal(ObjectivePtr inner, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper);
  /// Symmetric band ±band_i. Throws as above, and "banded.band" if a band_i < 0 or NaN.
  BandedGoal(ObjectivePtr inner, const Eigen::VectorXd& band);

  std::string type() const override { return "banded"; }
  int num_residuals() const override { return static_cast<int>(lower_.size()); }
  void Evaluate(const Kinematics& kin, Eigen::Ref<Eigen::VectorXd> r,
                Eigen::Ref<Eigen::MatrixXd>* J) const override;
  GoalError ErrorOf(const Eigen::Ref<const Eigen::VectorXd>& r) const override;
  bool is_preference() const override { return inner_->is_preference(); }
  bool AppendFrames(std::vector<FrameId>* frames) const override {
    return inner_->AppendFrames(frames);
  }

  const ObjectivePtr& inner() const { return inner_; }
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }

 private:
  ObjectivePtr inner_;
  Eigen::VectorXd lower_, upper_;
};

}  // namespace ikopt
