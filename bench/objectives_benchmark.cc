// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Goal-evaluation micro-benchmarks: the cost of one goal's residual, and of its residual plus
// Jacobian, on Panda (the shared models folder's panda.urdf, 8 DOF: the embedded default model
// has the same kinematics but no masses, which the support-polygon goal needs), for EVERY goal
// type: the instances come from the same registry as the conformance test
// (tests/support/goal_registry.h), so a new goal type is benchmarked the day it is enrolled.
//
// Forward kinematics is NOT timed: 64 seeded random configurations are updated into 64
// Kinematics workspaces before the timed loop and cycled through (the goals are active there:
// they were built attained at a different configuration). The residual+Jacobian loop includes
// zeroing the m × n Jacobian block, as the problem evaluator does.
//
// Run: objectives_benchmark --benchmark_min_time=0.2
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "io/urdf_loader.h"
#include "objectives/objective.h"
#include "skeleton/kinematics.h"
#include "tests/support/goal_registry.h"

#ifndef IKOPT_MODELS_DIR
#error "IKOPT_MODELS_DIR (the shared models folder) must be defined by the build"
#endif

namespace ikopt {
namespace {

struct Workspaces {
  std::shared_ptr<const Skeleton> skeleton;
  std::vector<Kinematics> kin;
};

const Workspaces& Panda() {
  static const Workspaces* w = [] {
    auto* out = new Workspaces;
    auto loaded = LoadUrdfFile(std::string(IKOPT_MODELS_DIR) + "/panda/panda.urdf");
    if (!loaded.ok()) {
      std::fprintf(stderr, "objectives_benchmark: %s\n", loaded.error().c_str());
      std::exit(1);
    }
    out->skeleton = std::make_shared<const Skeleton>(std::move(loaded).value());
    std::mt19937_64 rng(20240601);
    for (int k = 0; k < 64; ++k) {
      out->kin.emplace_back(*out->skeleton);
      out->kin.back().Update(testing::RandomGoalConfiguration(*out->skeleton, rng));
    }
    return out;
  }();
  return *w;
}

ObjectivePtr MakeGoal(const testing::GoalFactory& factory) {
  const Workspaces& w = Panda();
  std::mt19937_64 rng(7);
  Kinematics kin(*w.skeleton);
  kin.Update(testing::RandomGoalConfiguration(*w.skeleton, rng));
  return factory.make(*w.skeleton, kin, rng);
}

void BM_GoalResidual(benchmark::State& state, const testing::GoalFactory& factory) {
  const Workspaces& w = Panda();
  const ObjectivePtr goal = MakeGoal(factory);
  Eigen::VectorXd r(goal->num_residuals());
  size_t k = 0;
  for (auto _ : state) {
    goal->Evaluate(w.kin[k++ & 63], r, nullptr);
    benchmark::DoNotOptimize(r.data());
    benchmark::ClobberMemory();
  }
  state.counters["residuals"] = goal->num_residuals();
}

void BM_GoalResidualJacobian(benchmark::State& state, const testing::GoalFactory& factory) {
  const Workspaces& w = Panda();
  const ObjectivePtr goal = MakeGoal(factory);
  const int m = goal->num_residuals();
  Eigen::VectorXd r(m);
  Eigen::MatrixXd J(m, w.skeleton->num_dofs());
  size_t k = 0;
  for (auto _ : state) {
    J.setZero();
    Eigen::Ref<Eigen::MatrixXd> Jr(J);
    goal->Evaluate(w.kin[k++ & 63], r, &Jr);
    benchmark::DoNotOptimize(J.data());
    benchmark::ClobberMemory();
  }
  state.counters["residuals"] = m;
}

}  // namespace
}  // namespace ikopt

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  static const std::vector<ikopt::testing::GoalFactory> factories =
      ikopt::testing::AllGoalFactories();
  for (const auto& f : factories) {
    benchmark::RegisterBenchmark(("BM_GoalResidual/" + f.type).c_str(), ikopt::BM_GoalResidual, f);
  }
  for (const auto& f : factories) {
    benchmark::RegisterBenchmark(("BM_GoalResidualJacobian/" + f.type).c_str(),
                                 ikopt::BM_GoalResidualJacobian, f);
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
