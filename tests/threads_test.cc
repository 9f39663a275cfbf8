// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Sharing across threads (DESIGN.md: one immutable Skeleton for all, a solver object per
// thread): many threads solve the SAME Problem (and so the same Skeleton and the same goal
// objects) at once, each with its own Solver, and must get exactly what one thread gets. The
// loaders are hammered concurrently too (urdfdom's global log handler is swapped under a
// mutex). Run under ThreadSanitizer by the "tsan" preset (CTest label `threads`), where a data
// race is a failure.
#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "io/bvh.h"
#include "io/urdf_loader.h"
#include "objectives/aim_goal.h"
#include "objectives/pose_goal.h"
#include "solver/batch.h"
#include "solver/solver.h"
#include "tests/support/test_support.h"

namespace ikopt {
namespace {

constexpr int kThreads = 8;

bool SameBits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<size_t>(a.size())) == 0;
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// One problem with several goal types on a floating-base humanoid (a tree): two pose goals and
// an aim goal, all attained at a random configuration (so reachable).
Problem AtlasProblem(const std::shared_ptr<const Skeleton>& sk) {
  Kinematics kin(*sk);
  std::mt19937_64 rng(5);
  kin.Update(testing::RandomConfiguration(*sk, rng));
  const FrameId l_hand = sk->GetFrame("l_hand"), r_foot = sk->GetFrame("r_foot");
  const FrameId head = sk->GetFrame("head"), r_hand = sk->GetFrame("r_hand");
  Problem p(sk);
  p.AddGoal(std::make_shared<PoseGoal>(*sk, l_hand, kin.FramePose(l_hand)));
  p.AddGoal(std::make_shared<PoseGoal>(*sk, r_foot, kin.FramePose(r_foot)));
  const Eigen::Vector3d axis_F =
      kin.FrameRotation(head).transpose() * (kin.FramePosition(r_hand) - kin.FramePosition(head));
  p.AddGoal(std::make_shared<AimGoal>(*sk, head, axis_F, kin.FramePosition(r_hand)));
  return p;
}

TEST(Threads, ManySolversShareOneSkeletonAndOneProblem) {
  IKOPT_SKIP_WITHOUT_MODELS("atlas/atlas_minimal_contact.urdf");
  auto sk = std::make_shared<const Skeleton>(
      testing::LoadModel("atlas/atlas_minimal_contact.urdf", /*floating_base=*/true));
  const Problem problem = AtlasProblem(sk);
  SolverOptions options;
  options.max_restarts = 3;
  for (const std::string solver_name : {"default", "lm", "ceres", "nlopt", "dls"}) {
    SCOPED_TRACE(solver_name);
    const SolveResult reference = MakeSolver(solver_name)->Solve(problem, options);
    EXPECT_TRUE(reference.converged()) << reference.message;
    std::vector<std::vector<SolveResult>> got(kThreads);
    std::vector<std::thread> pool;
    for (int t = 0; t < kThreads; ++t) {
      pool.emplace_back([&, t] {
        auto solver = MakeSolver(solver_name);
        for (int rep = 0; rep < 3; ++rep) got[t].push_back(solver->Solve(problem, options));
      });
    }
    for (std::thread& th : pool) th.join();
    for (int t = 0; t < kThreads; ++t) {
      for (const SolveResult& r : got[t]) {
        EXPECT_TRUE(SameBits(r.q, reference.q)) << "thread " << t;
        EXPECT_EQ(r.status, reference.status) << "thread " << t;
        EXPECT_EQ(r.iterations, reference.iterations) << "thread " << t;
        EXPECT_EQ(r.evaluations, reference.evaluations) << "thread " << t;
      }
    }
  }
}

TEST(Threads, BatchOverOneSharedProblemOnManyThreads) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  auto sk = std::make_shared<const Skeleton>(testing::LoadModel("panda/panda.urdf"));
  Kinematics kin(*sk);
  std::mt19937_64 rng(8);
  kin.Update(testing::RandomConfiguration(*sk, rng));
  Problem problem(sk);
  const FrameId tip = sk->GetFrame("panda_hand_tcp");
  problem.AddGoal(std::make_shared<PoseGoal>(*sk, tip, kin.FramePose(tip)));
  // The same problem 64 times: every worker reads it at once. Each entry i gets restart seed
  // options.seed + i, so entry i equals a lone Solve with that seed.
  const std::vector<const Problem*> problems(64, &problem);
  SolverOptions options;
  const auto results = SolveBatch(problems, options, "default", kThreads);
  ASSERT_EQ(results.size(), problems.size());
  auto solver = MakeSolver("default");
  for (size_t i = 0; i < results.size(); ++i) {
    SolverOptions o = options;
    o.seed = options.seed + i;
    const SolveResult alone = solver->Solve(problem, o);
    EXPECT_TRUE(SameBits(results[i].q, alone.q)) << i;
    EXPECT_EQ(results[i].status, alone.status) << i;
    EXPECT_TRUE(results[i].converged()) << results[i].message;
  }
}

TEST(Threads, KinematicsWorkspacesShareOneSkeleton) {
  auto sk = std::make_shared<const Skeleton>(testing::MixedJointSkeleton());
  std::mt19937_64 rng(4);
  std::vector<Eigen::VectorXd> qs;
  for (int i = 0; i < 50; ++i) qs.push_back(testing::RandomConfiguration(*sk, rng));
  // Reference on this thread.
  std::vector<Eigen::MatrixXd> ref;
  {
    Kinematics kin(*sk);
    for (const auto& q : qs) {
      kin.Update(q);
      Eigen::MatrixXd J, Jc;
      kin.FrameJacobian(sk->GetFrame("tool"), &J);
      kin.CenterOfMassJacobian(&Jc);
      Eigen::MatrixXd both(J.rows() + Jc.rows(), J.cols());
      both << J, Jc;
      ref.push_back(both);
    }
  }
  std::atomic<int> mismatches{0};
  std::vector<std::thread> pool;
  for (int t = 0; t < kThreads; ++t) {
    pool.emplace_back([&] {
      Kinematics kin(*sk);
      for (size_t i = 0; i < qs.size(); ++i) {
        kin.Update(qs[i]);
        Eigen::MatrixXd J, Jc;
        kin.FrameJacobian(sk->GetFrame("tool"), &J);
        kin.CenterOfMassJacobian(&Jc);
        Eigen::MatrixXd both(J.rows() + Jc.rows(), J.cols());
        both << J, Jc;
        if (!(both.array() == ref[i].array()).all()) ++mismatches;
      }
    });
  }
  for (std::thread& th : pool) th.join();
  EXPECT_EQ(mismatches.load(), 0);
}

TEST(Threads, LoadersRunConcurrently) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf", "bvh_cmu/131_01.bvh");
  const std::string urdf = ReadText(testing::ModelPath("panda/panda.urdf"));
  const std::string bad_urdf = urdf.substr(0, urdf.size() / 2);
  const std::string bvh = ReadText(testing::ModelPath("bvh_cmu/131_01.bvh")).substr(0, 8000);
  std::atomic<int> failures{0};
  std::vector<std::thread> pool;
  for (int t = 0; t < kThreads; ++t) {
    pool.emplace_back([&, t] {
      for (int rep = 0; rep < 5; ++rep) {
        const auto good = LoadUrdfString(urdf, "panda.urdf");
        if (!good.ok() || good->num_dofs() != 8) ++failures;
        const auto bad = LoadUrdfString(bad_urdf, "half.urdf");
        if (bad.ok() || bad.error().rfind("half.urdf", 0) != 0) ++failures;
        // A truncated BVH: an error, concurrently with the others.
        const auto clip = ReadBvhString(bvh, "cut" + std::to_string(t) + ".bvh");
        if (clip.ok()) ++failures;
      }
    });
  }
  for (std::thread& th : pool) th.join();
  EXPECT_EQ(failures.load(), 0);
}

}  // namespace
}  // namespace ikopt
