// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Two ways to add a goal to ikopt, both checked by the same gradient checker and then solved
// together on the embedded Panda:
//   (a) a small class with an analytic Jacobian: subclass ikopt::Objective;
//   (b) a templated functor of one frame's pose, differentiated by Ceres Jets
//       (objectives/autodiff_goal.h, the only ikopt header that needs Ceres).
// Exit code 0 only if both Jacobians pass the check and the solve converges.
#include <cstdio>
#include <memory>

#include "io/urdf_loader.h"
#include "objectives/autodiff_goal.h"
#include "objectives/gradient_check.h"
#include "objectives/jacobian_ops.h"
#include "solver/solver.h"

// (a) The tool point at height h: r = z(p_WF) − h (m), J = e_zᵀ ∂p_WF/∂θ.
class HeightGoal final : public ikopt::Objective {
 public:
  HeightGoal(ikopt::FrameId frame, double h) : frame_(frame), h_(h) {}
  std::string type() const override { return "height"; }
  int num_residuals() const override { return 1; }
  void Evaluate(const ikopt::Kinematics& kin, Eigen::Ref<Eigen::VectorXd> r,
                Eigen::Ref<Eigen::MatrixXd>* J) const override {
    const Eigen::Vector3d p_WF = kin.FramePosition(frame_);
    r[0] = p_WF.z() - h_;
    if (J) ikopt::AddProjectedPointJacobian(kin, frame_, p_WF, Eigen::Vector3d::UnitZ(), J->row(0));
  }
  ikopt::GoalError ErrorOf(const Eigen::Ref<const Eigen::VectorXd>& r) const override {
    ikopt::GoalError e;
    e.position = r.norm();
    return e;
  }

 private:
  ikopt::FrameId frame_;
  double h_;
};

// (b) The tool's z axis points down: r = R_WF e_z − (0, 0, −1) (unitless).
struct ToolDown {
  template <class T>
  bool operator()(const Eigen::Matrix<T, 3, 1>& /*p_WF*/, const Eigen::Matrix<T, 3, 3>& R_WF,
                  T* r) const {
    r[0] = R_WF(0, 2);
    r[1] = R_WF(1, 2);
    r[2] = R_WF(2, 2) + T(1.0);
    return true;
  }
};

int main() {
  const auto skeleton = std::make_shared<const ikopt::Skeleton>(ikopt::LoadDefaultModel());
  const ikopt::FrameId tcp = skeleton->GetFrame("panda_hand_tcp");
  const ikopt::ObjectivePtr height = std::make_shared<HeightGoal>(tcp, 0.25);
  const ikopt::ObjectivePtr down =
      ikopt::MakeAutoDiffFrameGoal<3>(*skeleton, tcp, ToolDown{}, "tool_down");

  // The same checker for both, at a few configurations.
  bool ok = true;
  Eigen::VectorXd q = skeleton->MidConfiguration();
  for (int i = 0; i < 5; ++i) {
    q.head(7) += Eigen::VectorXd::Constant(7, 0.1 * i);
    for (const auto& goal : {height, down}) {
      const ikopt::GradientCheckResult c = ikopt::CheckObjectiveJacobian(*goal, *skeleton, q);
      std::printf("%-10s q#%d: max relative Jacobian error %.2e %s\n", goal->type().c_str(), i,
                  c.max_relative_error, c.ok(1e-6) ? "ok" : c.problem.c_str());
      ok = ok && c.ok(1e-6);
    }
  }

  // Both goals in one problem, solved by the default backend.
  ikopt::Problem problem(skeleton);
  problem.AddGoal(height, 1.0, "height");
  problem.AddGoal(down, 1.0, "tool_down");
  const auto solver = ikopt::MakeSolver("default");
  const ikopt::SolveResult result = solver->Solve(problem, ikopt::SolverOptions{});
  std::printf("solve: %s (%s), cost %.3e\n", ikopt::SolveStatusName(result.status),
              result.message.c_str(), result.cost);
  for (const ikopt::TermReport& t : result.terms) {
    std::printf("  %-10s |r| = %.2e\n", t.name.c_str(), t.residual.norm());
  }
  return ok && result.converged() ? 0 : 1;
}
