// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Kinematics micro-benchmarks: forward kinematics (one pass over the tree) and FK plus frame
// Jacobians, for
//   panda   — 7 DOF, tip panda_link8;
//   atlas   — floating base + 30 joints (36 DOF), every leaf frame (LeafFrames());
//   chain100 — a 100-DOF spatial chain built in code (revolute axes cycling x, y, z).
// BM_FkJacobiansActive restricts FK to the segments supporting the timed frames, as the solver
// does. Configurations are drawn (seeded) before the timed loop and cycled through, so the timings
// include the trigonometry of varying angles but no random number generation.
//
// Run: kinematics_benchmark --benchmark_min_time=0.2
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "io/urdf_loader.h"
#include "skeleton/kinematics.h"
#include "skeleton/skeleton.h"

#ifndef IKOPT_MODELS_DIR
#error "IKOPT_MODELS_DIR (the shared models folder) must be defined by the build"
#endif

namespace ikopt {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Model {
  std::string name;
  std::shared_ptr<const Skeleton> skeleton;
  std::vector<FrameId> tips;  // frames whose Jacobians are timed
  std::vector<Eigen::VectorXd> configurations;
};

std::vector<Eigen::VectorXd> RandomConfigurations(const Skeleton& sk, int count) {
  std::mt19937_64 rng(20240601);
  std::vector<Eigen::VectorXd> qs;
  for (int k = 0; k < count; ++k) {
    Eigen::VectorXd q(sk.num_dofs());
    for (int i = 0; i < sk.num_dofs(); ++i) {
      const double span = sk.dof_is_translation(i) ? 1.0 : kPi;
      const double lo = std::isfinite(sk.lower_limits()[i]) ? sk.lower_limits()[i] : -span;
      const double hi = std::isfinite(sk.upper_limits()[i]) ? sk.upper_limits()[i] : span;
      q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
    }
    qs.push_back(q);
  }
  return qs;
}

Model LoadUrdfModel(const std::string& name, const std::string& file, bool floating,
                    const std::vector<std::string>& tips) {
  UrdfOptions options;
  options.floating_base = floating;
  auto sk = LoadUrdfFile(std::string(IKOPT_MODELS_DIR) + "/" + file, options);
  if (!sk.ok()) {
    std::fprintf(stderr, "kinematics_benchmark: %s\n", sk.error().c_str());
    std::exit(1);
  }
  Model m;
  m.name = name;
  m.skeleton = std::make_shared<const Skeleton>(std::move(sk).value());
  if (tips.empty()) {
    m.tips = m.skeleton->LeafFrames();
  } else {
    for (const std::string& t : tips) m.tips.push_back(m.skeleton->GetFrame(t));
  }
  return m;
}

// A spatial chain of n revolute joints, 0.1 m apart, axes cycling x, y, z; frame "tip".
Model MakeChain(int n) {
  SkeletonBuilder b("chain" + std::to_string(n));
  b.AddLink("link0");
  for (int i = 0; i < n; ++i) {
    b.AddLink("link" + std::to_string(i + 1));
    JointSpec j;
    j.name = "joint" + std::to_string(i + 1);
    j.type = JointType::kRevolute;
    j.parent_link = "link" + std::to_string(i);
    j.child_link = "link" + std::to_string(i + 1);
    j.X_PJ.translation() = Eigen::Vector3d(0.0, 0.0, i == 0 ? 0.0 : 0.1);
    j.axis = Eigen::Vector3d::Unit(i % 3);
    j.lower = -kPi;
    j.upper = kPi;
    b.AddJoint(j);
  }
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.0, 0.0, 0.1);
  b.AddFrame("tip", "link" + std::to_string(n), X);
  Model m;
  m.name = "chain" + std::to_string(n);
  m.skeleton = std::make_shared<const Skeleton>(b.Build());
  m.tips = {m.skeleton->GetFrame("tip")};
  return m;
}

void SetCounters(benchmark::State& state, const Model& m) {
  state.counters["dof"] = m.skeleton->num_dofs();
  state.counters["frames"] = static_cast<double>(m.tips.size());
  state.SetItemsProcessed(state.iterations());
}

// Forward kinematics only.
void BM_Fk(benchmark::State& state, const Model* m) {
  Kinematics kin(*m->skeleton);
  const size_t n = m->configurations.size();
  size_t k = 0;
  for (auto _ : state) {
    kin.Update(m->configurations[k]);
    benchmark::DoNotOptimize(kin.segment_position(m->skeleton->num_segments() - 1).data());
    k = k + 1 == n ? 0 : k + 1;
  }
  SetCounters(state, *m);
}

// Forward kinematics + the 6 × n Jacobian of every timed frame (into preallocated matrices).
// `active`: FK restricted to the segments that move those frames (Kinematics::SetActiveFrames,
// what the solver does); for Panda this skips the fingers, for Atlas and the chain it changes
// nothing (every segment supports a timed frame).
void BM_FkJacobians(benchmark::State& state, const Model* m, bool active) {
  Kinematics kin(*m->skeleton);
  if (active) kin.SetActiveFrames(m->tips);
  std::vector<Eigen::MatrixXd> J(m->tips.size(), Eigen::MatrixXd(6, m->skeleton->num_dofs()));
  const size_t n = m->configurations.size();
  size_t k = 0;
  for (auto _ : state) {
    kin.Update(m->configurations[k]);
    for (size_t t = 0; t < m->tips.size(); ++t) {
      kin.FrameJacobian(m->tips[t], &J[t]);
      benchmark::DoNotOptimize(J[t].data());
    }
    benchmark::ClobberMemory();
    k = k + 1 == n ? 0 : k + 1;
  }
  SetCounters(state, *m);
}

}  // namespace
}  // namespace ikopt

int main(int argc, char** argv) {
  using ikopt::Model;
  static std::vector<Model> models;
  models.push_back(ikopt::LoadUrdfModel("panda", "panda/panda.urdf", false, {"panda_link8"}));
  models.push_back(ikopt::LoadUrdfModel("atlas", "atlas/atlas_minimal_contact.urdf", true, {}));
  models.push_back(ikopt::MakeChain(100));
  for (Model& m : models) m.configurations = ikopt::RandomConfigurations(*m.skeleton, 64);
  for (const Model& m : models) {
    benchmark::RegisterBenchmark(("BM_Fk/" + m.name).c_str(), ikopt::BM_Fk, &m);
    const Model* mp = &m;
    benchmark::RegisterBenchmark(("BM_FkJacobians/" + m.name).c_str(), [mp](benchmark::State& st) {
      ikopt::BM_FkJacobians(st, mp, false);
    });
    benchmark::RegisterBenchmark(
        ("BM_FkJacobiansActive/" + m.name).c_str(),
        [mp](benchmark::State& st) { ikopt::BM_FkJacobians(st, mp, true); });
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
