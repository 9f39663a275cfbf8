// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Problem: skeleton + weighted goal terms + constraints + seed. The objective of one priority
// level k is
//   G_k(θ) = Σ_{soft i at level k} wᵢ |rᵢ(θ)|²   subject to   lower ≤ θ ≤ upper,  A θ {=,≤} b,
//                                                |r_j(θ)|∞ ≤ tol_j for hard terms,
// and the levels are lexicographic: G_k is minimised over the minimisers of G_0 … G_{k−1}
// (SolverOptions::priorities; kWeighted puts every term in one level, the Zhao–Badler sum).
// A Problem only describes; it is immutable while a solver reads it and can be shared by
// threads. Constructors and Add* throw std::invalid_argument naming the field at fault.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "constraints/joint_bounds.h"
#include "constraints/linear_constraints.h"
#include "objectives/objective.h"

namespace ikopt {

/// One term of a problem.
struct Term {
  ObjectivePtr objective;
  double weight = 1.0;  ///< wᵢ ≥ 0
  std::string name;     ///< for reports; defaults to "<type>#<index>"
  /// Hard goal: a constraint |rᵢ|∞ ≤ hard_tolerance for backends with nonlinear constraints.
  bool hard = false;
  double hard_tolerance = 1e-6;
  /// Per-goal tolerances (< 0: the solver options' ones).
  double position_tolerance = -1.0;
  double rotation_tolerance = -1.0;
  /// Priority level (0 = most important). Under SolverOptions::priorities = kLexicographic,
  /// level k is minimised only over the minimisers of the levels < k; weights matter only
  /// inside a level. < 0 (the default): automatic — goals at 0, preferences
  /// (Objective::is_preference: posture, smoothness, limit avoidance) at 1.
  int priority = -1;
};

class Problem {
 public:
  /// Throws std::invalid_argument if skeleton is null.
  explicit Problem(std::shared_ptr<const Skeleton> skeleton);

  const Skeleton& skeleton() const { return *skeleton_; }
  const std::shared_ptr<const Skeleton>& skeleton_ptr() const { return skeleton_; }

  /// Adds a soft goal with weight w ≥ 0. Throws on null objective or bad weight. The returned
  /// reference is valid until the next Add* (the terms are a vector).
  Term& AddGoal(ObjectivePtr objective, double weight = 1.0, const std::string& name = "");
  /// Adds a hard goal |r|∞ ≤ tolerance (nonlinear constraint; NLopt SLSQP).
  Term& AddHardGoal(ObjectivePtr objective, double tolerance, const std::string& name = "");
  const std::vector<Term>& terms() const { return terms_; }
  std::vector<Term>& mutable_terms() { return terms_; }

  JointBounds& bounds() { return bounds_; }
  const JointBounds& bounds() const { return bounds_; }
  LinearConstraints& linear_constraints() { return linear_; }
  const LinearConstraints& linear_constraints() const { return linear_; }

  /// The seed θ₀ (default: the skeleton's mid-limit configuration). Not checked here: a seed
  /// with NaN or of the wrong size makes Solve return kInvalidInput naming "seed".
  void set_seed(const Eigen::VectorXd& seed) { seed_ = seed; }
  const Eigen::VectorXd& seed() const { return seed_; }

  /// Total number of residuals of the soft terms.
  int num_soft_residuals() const;

 private:
  std::shared_ptr<const Skeleton> skeleton_;
  std::vector<Term> terms_;
  JointBounds bounds_;
  LinearConstraints linear_;
  Eigen::VectorXd seed_;
};

}  // namespace ikopt
