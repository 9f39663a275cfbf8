// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// ikopt as a backend: load a model (a URDF file, or the embedded Panda), ask one frame to reach
// a pose that is known to be reachable (forward kinematics of another configuration), solve
// from the mid-limit seed and print the answer. Exit code 0 only if the solve converged.
//
//   link_as_backend [model.urdf [frame]]
//
// Only ikopt and Eigen headers are included; the backends (Ceres, NLopt) stay inside ikopt.
#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "io/urdf_loader.h"
#include "objectives/pose_goal.h"
#include "skeleton/kinematics.h"
#include "solver/problem.h"
#include "solver/solver.h"

int main(int argc, char** argv) {
  // 1. The model: immutable, shared by everything that works on it.
  std::shared_ptr<const ikopt::Skeleton> skeleton;
  if (argc > 1) {
    ikopt::Expected<ikopt::Skeleton> loaded = ikopt::LoadUrdfFile(argv[1]);
    if (!loaded.ok()) {
      std::fprintf(stderr, "link_as_backend: %s\n", loaded.error().c_str());
      return 1;
    }
    skeleton = std::make_shared<const ikopt::Skeleton>(std::move(loaded).value());
  } else {
    skeleton = std::make_shared<const ikopt::Skeleton>(ikopt::LoadDefaultModel());
  }

  // 2. The effector frame: argv[2], else panda_link8 on the default model, else the last leaf.
  std::string frame_name = argc > 2 ? argv[2] : (argc > 1 ? "" : "panda_link8");
  if (frame_name.empty()) frame_name = skeleton->frame(skeleton->LeafFrames().back()).name;
  const std::optional<ikopt::FrameId> frame = skeleton->FindFrame(frame_name);
  if (!frame) {
    std::fprintf(stderr, "link_as_backend: no frame '%s' in the model\n", frame_name.c_str());
    return 1;
  }

  // 3. A reachable target: the frame's pose at 30 % of each joint's range.
  Eigen::VectorXd q_target = skeleton->MidConfiguration();
  for (int i = 0; i < skeleton->num_dofs(); ++i) {
    const double lo = skeleton->lower_limits()[i], hi = skeleton->upper_limits()[i];
    q_target[i] = (std::isfinite(lo) && std::isfinite(hi)) ? lo + 0.3 * (hi - lo) : 0.3;
  }
  ikopt::Kinematics kin(*skeleton);
  kin.Update(q_target);
  const Eigen::Isometry3d X_WT = kin.FramePose(*frame);

  // 4. The problem: one pose goal; the joint limits are bounds; the seed is the mid-limits.
  ikopt::Problem problem(skeleton);
  problem.AddGoal(std::make_shared<ikopt::PoseGoal>(*skeleton, *frame, X_WT), 1.0, "reach");

  // 5. Solve with the default backend. Solve() never throws; the status is re-checked by ikopt.
  std::unique_ptr<ikopt::Solver> solver = ikopt::MakeSolver("default");
  const ikopt::SolverOptions options;
  const ikopt::SolveResult result = solver->Solve(problem, options);

  std::printf("model %s, frame %s, %d DOF\n", skeleton->name().c_str(), frame_name.c_str(),
              skeleton->num_dofs());
  std::printf("status %s: %s\n", ikopt::SolveStatusName(result.status), result.message.c_str());
  for (const ikopt::TermReport& t : result.terms) {
    std::printf("  %s (%s): position error %.3g m, rotation error %.3g rad, %s\n", t.name.c_str(),
                t.type.c_str(), t.error.position, t.error.rotation,
                t.satisfied ? "satisfied" : "NOT satisfied");
  }
  std::printf("iterations %d, restarts %d, %.1f us\n", result.iterations, result.restarts,
              result.time_s * 1e6);
  for (int i = 0; i < skeleton->num_dofs(); ++i) {
    std::printf("  %-24s % .6f\n", skeleton->dof_name(i).c_str(), result.q[i]);
  }
  return result.converged() ? 0 : 2;
}
