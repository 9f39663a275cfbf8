// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "objectives/joint_limit_avoidance_goal.h"

#include <cmath>
#include <stdexcept>

#include "objectives/check.h"

namespace ikopt {
namespace {

bool Bounded(double lo, double hi) { return std::isfinite(lo) && std::isfinite(hi) && lo < hi; }

}  // namespace

JointLimitAvoidanceGoal::JointLimitAvoidanceGoal(const Skeleton& skeleton,
                                                 const Eigen::VectorXd& lower,
                                                 const Eigen::VectorXd& upper,
                                                 double margin_fraction, double stiffness,
                                                 const std::vector<std::string>& dofs) {
  const std::string f = "joint_limit_avoidance";
  const int n = skeleton.num_dofs();
  if (lower.size() != n) throw std::invalid_argument(f + ".lower: size differs from the DOF");
  if (upper.size() != n) throw std::invalid_argument(f + ".upper: size differs from the DOF");
  for (int i = 0; i < n; ++i) {
    if (std::isnan(lower[i])) throw std::invalid_argument(f + ".lower: NaN");
    if (std::isnan(upper[i])) throw std::invalid_argument(f + ".upper: NaN");
    if (lower[i] > upper[i]) {
      throw std::invalid_argument(f + ".upper: below lower for '" + skeleton.dof_name(i) + "'");
    }
  }
  check::Finite(margin_fraction, f + ".margin");
  if (!(margin_fraction > 0.0 && margin_fraction <= 0.5)) {
    throw std::invalid_argument(f + ".margin: must be in (0, 0.5], got " +
                                std::to_string(margin_fraction));
  }
  check::Positive(stiffness, f + ".stiffness");
  sqrt_k_ = std::sqrt(stiffness);
  std::vector<int> chosen;
  if (dofs.empty()) {
    for (int i = 0; i < n; ++i) {
      if (Bounded(lower[i], upper[i])) chosen.push_back(i);
    }
    if (chosen.empty()) throw std::invalid_argument(f + ".joints: no DOF with finite limits");
  } else {
    std::vector<bool> seen(n, false);
    for (const std::string& name : dofs) {
      const int i = skeleton.GetDof(name, f + ".joints");
      if (!Bounded(lower[i], upper[i])) {
        throw std::invalid_argument(f + ".joints: '" + name + "' has no finite distinct limits");
      }
      if (!seen[i]) chosen.push_back(i);
      seen[i] = true;
    }
  }
  for (int i : chosen) {
    const double m = margin_fraction * (upper[i] - lower[i]);
    dofs_.push_back(i);
    low_edge_.push_back(lower[i] + m);
    high_edge_.push_back(upper[i] - m);
    inv_margin_.push_back(1.0 / m);
  }
}

JointLimitAvoidanceGoal::JointLimitAvoidanceGoal(const Skeleton& skeleton, double margin_fraction,
                                                 double stiffness,
                                                 const std::vector<std::string>& dofs)
    : JointLimitAvoidanceGoal(skeleton, skeleton.lower_limits(), skeleton.upper_limits(),
                              margin_fraction, stiffness, dofs) {}

void JointLimitAvoidanceGoal::Evaluate(const Kinematics& kin, Eigen::Ref<Eigen::VectorXd> r,
                                       Eigen::Ref<Eigen::MatrixXd>* J) const {
  const Eigen::VectorXd& q = kin.q();
  for (size_t k = 0; k < dofs_.size(); ++k) {
    const double t = q[dofs_[k]];
    double v = 0.0;
    if (t > high_edge_[k]) {
      v = t - high_edge_[k];
    } else if (t < low_edge_[k]) {
      v = t - low_edge_[k];
    }
    r[k] = sqrt_k_ * inv_margin_[k] * v;
    if (J && v != 0.0) (*J)(k, dofs_[k]) += sqrt_k_ * inv_margin_[k];
  }
}

}  // namespace ikopt
