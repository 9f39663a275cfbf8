// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// model_size --urdf FILE --tip LINK [--max-iterations N] [--phases load,solve]
// One model-size measurement (scripts/bench-model-size, docs/benchmarks.md "Model size"): the
// wall time of LoadUrdfFile (urdfdom's parse + our conversion + SkeletonBuilder::Build), of
// constructing the Kinematics workspace, and of one Solve of a position goal on LINK (the
// default solver, one attempt, no restarts, at most N iterations) whose target is the tip
// moved by 1.4 cm from the zero configuration (reachable: the chain bends). Prints one JSON
// object with wall and process CPU times (the CPU time is what to compare on a shared machine:
// the wall time grows with the load). Peak memory is measured by the caller
// (/usr/bin/time -f %M).
//
// Single-threaded (the loader's own parse thread aside).
#include <CLI/CLI.hpp>
#include <time.h>

#include <chrono>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "io/urdf_loader.h"
#include "objectives/position_goal.h"
#include "skeleton/kinematics.h"
#include "solver/solver.h"

int main(int argc, char** argv) {
  CLI::App app{"One model-size measurement: load, workspace, one solve"};
  std::string urdf, tip;
  int max_iterations = 10;
  bool solve = true;
  app.add_option("--urdf", urdf, "URDF file")->required();
  app.add_option("--tip", tip, "link of the position goal")->required();
  app.add_option("--max-iterations", max_iterations, "iteration cap of the solve")
      ->capture_default_str();
  app.add_flag("!--no-solve", solve, "load only");
  CLI11_PARSE(app, argc, argv);
  using Clock = std::chrono::steady_clock;
  auto seconds = [](Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
  };
  // Process CPU time (the loader parses on its own thread, which this includes).
  auto cpu = [] {
    timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  };
  nlohmann::ordered_json out;
  const double c0 = cpu();
  const auto t0 = Clock::now();
  ikopt::Expected<ikopt::Skeleton> loaded = ikopt::LoadUrdfFile(urdf);
  const auto t1 = Clock::now();
  const double c1 = cpu();
  if (!loaded.ok()) {
    std::cerr << "model_size: " << loaded.error() << "\n";
    return 1;
  }
  auto sk = std::make_shared<const ikopt::Skeleton>(std::move(loaded).value());
  out["dofs"] = sk->num_dofs();
  out["load_s"] = seconds(t0, t1);
  out["load_cpu_s"] = c1 - c0;
  if (solve) {
    const auto t2 = Clock::now();
    ikopt::Kinematics kin(*sk);
    kin.Update(Eigen::VectorXd::Zero(sk->num_dofs()));
    const auto t3 = Clock::now();
    out["kinematics_s"] = seconds(t2, t3);
    const ikopt::FrameId f = sk->GetFrame(tip);
    const Eigen::Vector3d target = kin.FramePosition(f) + Eigen::Vector3d(0.01, 0.0, -0.01);
    ikopt::Problem problem(sk);
    problem.AddGoal(std::make_shared<ikopt::PositionGoal>(*sk, f, target));
    ikopt::SolverOptions so;
    so.max_iterations = max_iterations;
    so.max_restarts = 0;
    std::unique_ptr<ikopt::Solver> solver = ikopt::MakeSolver("default");
    const double c4 = cpu();
    const auto t4 = Clock::now();
    const ikopt::SolveResult r = solver->Solve(problem, so);
    const auto t5 = Clock::now();
    const double c5 = cpu();
    out["solve_s"] = seconds(t4, t5);
    out["solve_cpu_s"] = c5 - c4;
    out["iterations"] = r.iterations;
    out["converged"] = r.converged();
    kin.Update(r.q);
    out["position_error_m"] = (kin.FramePosition(f) - target).norm();
  }
  std::cout << out.dump() << "\n";
  return 0;
}
