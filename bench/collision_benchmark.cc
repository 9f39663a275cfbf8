// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// The all-pairs self-distance query with gradients: CollisionGoal::Evaluate with the Jacobian
// on the Panda (mesh hulls), the iiwa14 (primitive cylinders + two mesh hulls) and the iiwa14
// sphere model (one cylinder on link 0, one to three spheres per other link), over random
// configurations within the limits (FK excluded: the workspace is updated outside the timed
// loop). "all" uses a margin so large that the broad phase never skips a pair (every checked
// pair runs the narrow phase); "margin1cm" is the goal as used (margin 0.01 m, band 0.005 m).
// A benchmark whose model is absent says so and exits.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "io/collision_loader.h"
#include "io/urdf_loader.h"
#include "objectives/collision_goal.h"

#ifndef IKOPT_MODELS_DIR
#error "IKOPT_MODELS_DIR (the shared models folder) must be defined by the build"
#endif

namespace {

using namespace ikopt;

struct Case {
  std::shared_ptr<const Skeleton> skeleton;
  std::shared_ptr<const CollisionGoal> goal;
  std::vector<Eigen::VectorXd> configurations;
};

bool MakeCase(const std::string& file, double margin, Case* c, std::string* why) {
  const std::string path = std::string(IKOPT_MODELS_DIR) + "/" + file;
  auto sk = LoadUrdfFile(path);
  if (!sk.ok()) {
    *why = sk.error();
    return false;
  }
  c->skeleton = std::make_shared<const Skeleton>(std::move(sk).value());
  auto setup = LoadUrdfCollision(path, *c->skeleton);
  if (!setup.ok()) {
    *why = setup.error();
    return false;
  }
  CollisionGoalOptions o;
  o.margin = margin;
  o.smoothing = 0.005;
  c->goal = std::make_shared<CollisionGoal>(*c->skeleton, setup->model, setup->allowed, o);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Skeleton& s = *c->skeleton;
  for (int k = 0; k < 64; ++k) {
    Eigen::VectorXd q(s.num_dofs());
    for (int i = 0; i < q.size(); ++i) {
      const double lo = std::isfinite(s.lower_limits()[i]) ? s.lower_limits()[i] : -M_PI;
      const double hi = std::isfinite(s.upper_limits()[i]) ? s.upper_limits()[i] : M_PI;
      q[i] = lo + (hi - lo) * u(rng);
    }
    c->configurations.push_back(q);
  }
  return true;
}

void BM_SelfDistanceWithGradient(benchmark::State& state, const std::string& file, double margin) {
  Case c;
  std::string why;
  if (!MakeCase(file, margin, &c, &why)) {
    state.SkipWithError(why.c_str());
    return;
  }
  const int m = c.goal->num_residuals();
  std::vector<Kinematics> kins;
  for (const auto& q : c.configurations) {
    kins.emplace_back(*c.skeleton);
    kins.back().Update(q);
  }
  Eigen::VectorXd r(m);
  Eigen::MatrixXd J(m, c.skeleton->num_dofs());
  size_t k = 0;
  for (auto _ : state) {
    J.setZero();
    Eigen::Ref<Eigen::MatrixXd> Jr(J);
    c.goal->Evaluate(kins[k], r, &Jr);
    benchmark::DoNotOptimize(r.data());
    benchmark::DoNotOptimize(J.data());
    k = (k + 1) % kins.size();
  }
  state.counters["pairs"] = m;
  state.counters["per_pair_ns"] = benchmark::Counter(
      static_cast<double>(m) * state.iterations() * 1e-9,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

BENCHMARK_CAPTURE(BM_SelfDistanceWithGradient, panda_hulls_all, std::string("panda/panda.urdf"),
                  100.0);
BENCHMARK_CAPTURE(BM_SelfDistanceWithGradient, panda_hulls_margin1cm,
                  std::string("panda/panda.urdf"), 0.01);
BENCHMARK_CAPTURE(BM_SelfDistanceWithGradient, iiwa14_primitives_all,
                  std::string("iiwa14/iiwa14_primitive_collision.urdf"), 100.0);
BENCHMARK_CAPTURE(BM_SelfDistanceWithGradient, iiwa14_primitives_margin1cm,
                  std::string("iiwa14/iiwa14_primitive_collision.urdf"), 0.01);
BENCHMARK_CAPTURE(BM_SelfDistanceWithGradient, iiwa14_spheres_all,
                  std::string("iiwa14/iiwa14_spheres_collision.urdf"), 100.0);
BENCHMARK_CAPTURE(BM_SelfDistanceWithGradient, iiwa14_spheres_margin1cm,
                  std::string("iiwa14/iiwa14_spheres_collision.urdf"), 0.01);

}  // namespace

BENCHMARK_MAIN();
