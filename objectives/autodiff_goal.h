// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// AutoDiffFrameGoal: a custom goal on the pose of ONE frame, written as a templated functor
// and differentiated automatically with Ceres Jets (forward mode, 6 directional derivatives).
//
// OPT-IN HEADER: it includes <ceres/jet.h>, so code that includes it must find Ceres and link
// Ceres::ceres (the rest of ikopt's public headers need only Eigen). The library itself does
// not include this header.
//
// The functor (copyable; const call operator; no global state):
//   struct MyResidual {
//     template <class T>
//     bool operator()(const Eigen::Matrix<T, 3, 1>& p_WF,   // frame origin in W, m
//                     const Eigen::Matrix<T, 3, 3>& R_WF,   // frame orientation in W
//                     T* residual) const;                  // kNumResiduals entries
//   };
// Chain rule (the same as the built-in goals): with e = (p_WF, R_WF) and a world-frame
// rotation perturbation δ (R_WF(δ) = exp([δ]×) R_WF, first order (I + [δ]×) R_WF),
//   J = [∂r/∂p  ∂r/∂δ] · [J_v; J_ω]   (m × 6 by Jets, times the 6 × n frame Jacobian of
//                                      Kinematics::AddFrameJacobian, rows [v; ω] in W).
// ∂r/∂δ is exact for any functor smooth in R_WF (the Jet seeds R_WF + [δ]× R_WF, whose
// derivative at δ = 0 equals that of exp([δ]×) R_WF).
//
// A functor returning false marks a numerical failure: the residual is set to NaN, which the
// problem evaluator reports as kNumericalFailure (it never throws). ErrorOf reports |r| as
// `other` unless constructed with kPosition or kRotation units.
//
// Thread-safety: immutable; Evaluate may run concurrently with distinct Kinematics provided
// the functor's call operator is itself thread-safe (const, no mutable state).
#pragma once

#include <ceres/jet.h>

#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "objectives/check.h"
#include "objectives/objective.h"
#include "objectives/so3.h"

namespace ikopt {

/// What the residual of a custom goal measures, for the solver's tolerance test.
enum class ResidualUnits { kOther, kPosition, kRotation };

template <class Functor, int kNumResiduals>
class AutoDiffFrameGoal final : public Objective {
  static_assert(kNumResiduals > 0, "kNumResiduals must be positive");

 public:
  /// Throws std::invalid_argument naming "<type>.frame" if the frame is not in `skeleton`,
  /// or "<type>.type" if the type name is empty.
  AutoDiffFrameGoal(const Skeleton& skeleton, FrameId frame, Functor functor,
                    std::string type = "autodiff", ResidualUnits units = ResidualUnits::kOther)
      : frame_(frame), functor_(std::move(functor)), type_(std::move(type)), units_(units) {
    if (type_.empty()) throw std::invalid_argument("autodiff.type: empty");
    CheckFrame(skeleton, frame, type_ + ".frame");
  }

  std::string type() const override { return type_; }
  int num_residuals() const override { return kNumResiduals; }

  void Evaluate(const Kinematics& kin, Eigen::Ref<Eigen::VectorXd> r,
                Eigen::Ref<Eigen::MatrixXd>* J) const override {
    const Eigen::Vector3d p_WF = kin.FramePosition(frame_);
    const Eigen::Matrix3d R_WF = kin.FrameRotation(frame_);
    if (J == nullptr) {
      double res[kNumResiduals];
      const bool ok = functor_(p_WF, R_WF, res);
      for (int i = 0; i < kNumResiduals; ++i) r[i] = ok ? res[i] : kNaN;
      return;
    }
    using Jet = ceres::Jet<double, 6>;
    Eigen::Matrix<Jet, 3, 1> p;
    Eigen::Matrix<Jet, 3, 3> R;
    for (int a = 0; a < 3; ++a) p[a] = Jet(p_WF[a], a);
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) R(a, b) = Jet(R_WF(a, b));
    }
    // d/dδ_k of (I + [δ]×) R_WF = [e_k]× R_WF: row a of e_k × (column b).
    for (int k = 0; k < 3; ++k) {
      const Eigen::Matrix3d dR = so3::Hat(Eigen::Vector3d::Unit(k)) * R_WF;
      for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) R(a, b).v[3 + k] = dR(a, b);
      }
    }
    Jet res[kNumResiduals];
    if (!functor_(p, R, res)) {
      r.setConstant(kNaN);
      return;
    }
    Eigen::Matrix<double, kNumResiduals, 6> D;
    for (int i = 0; i < kNumResiduals; ++i) {
      r[i] = res[i].a;
      D.row(i) = res[i].v.transpose();
    }
    Eigen::Matrix<double, 6, Eigen::Dynamic> J_frame =
        Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, kin.skeleton().num_dofs());
    kin.AddFrameJacobian(frame_, p_WF, J_frame);
    J->noalias() += D * J_frame;
  }

  GoalError ErrorOf(const Eigen::Ref<const Eigen::VectorXd>& r) const override {
    GoalError e;
    const double v = r.norm();
    switch (units_) {
      case ResidualUnits::kPosition:
        e.position = v;
        break;
      case ResidualUnits::kRotation:
        e.rotation = v;
        break;
      case ResidualUnits::kOther:
        e.other = v;
        break;
    }
    return e;
  }

  bool AppendFrames(std::vector<FrameId>* frames) const override {
    frames->push_back(frame_);
    return true;
  }

  FrameId frame() const { return frame_; }
  const Functor& functor() const { return functor_; }

 private:
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  FrameId frame_;
  Functor functor_;
  std::string type_;
  ResidualUnits units_;
};

/// Convenience: MakeAutoDiffFrameGoal<3>(skeleton, frame, MyResidual{...}, "my_goal").
template <int kNumResiduals, class Functor>
ObjectivePtr MakeAutoDiffFrameGoal(const Skeleton& skeleton, FrameId frame, Functor functor,
                                   std::string type = "autodiff",
                                   ResidualUnits units = ResidualUnits::kOther) {
  return std::make_shared<const AutoDiffFrameGoal<Functor, kNumResiduals>>(
      skeleton, frame, std::move(functor), std::move(type), units);
}

}  // namespace ikopt
