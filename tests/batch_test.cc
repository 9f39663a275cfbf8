// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// SolveBatch and determinism: the same problem and seed give bit-identical θ across runs, for
// every backend, and a batch gives the same answers for 1 and 2 threads as solving one by one
// with seed + index.
#include "solver/batch.h"

#include <gtest/gtest.h>

#include <atomic>
#include <random>
#include <vector>

#include "objectives/pose_goal.h"
#include "solver/solver.h"
#include "tests/support/test_support.h"

namespace ikopt {
namespace {

// Panda pose targets from random configurations (fingers locked), solved from mid-limit.
std::vector<Problem> PandaProblems(int count, std::uint64_t seed) {
  auto sk = std::make_shared<const Skeleton>(testing::LoadModel("panda/panda.urdf"));
  const FrameId tip = sk->GetFrame("panda_link8");
  Kinematics kin(*sk);
  std::mt19937_64 rng(seed);
  std::vector<Problem> problems;
  for (int i = 0; i < count; ++i) {
    Problem p(sk);
    p.bounds().Lock(*sk, "panda_finger_joint1", 0.02);
    kin.Update(p.bounds().Project(testing::RandomConfiguration(*sk, rng)));
    p.AddGoal(std::make_shared<PoseGoal>(*sk, tip, kin.FramePose(tip)));
    problems.push_back(std::move(p));
  }
  return problems;
}

TEST(Determinism, SameProblemAndSeedGiveBitIdenticalAnswers) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  const std::vector<Problem> problems = PandaProblems(10, 99);
  for (const char* name : {"lm", "ceres", "nlopt"}) {
    SCOPED_TRACE(name);
    SolverOptions opt;
    opt.seed = 1234;
    auto a = MakeSolver(name), b = MakeSolver(name);
    for (const Problem& p : problems) {
      const SolveResult first = a->Solve(p, opt);
      const SolveResult again = a->Solve(p, opt);  // same object, reused
      const SolveResult other = b->Solve(p, opt);  // fresh object
      EXPECT_TRUE(first.converged()) << first.message;
      EXPECT_EQ(first.q, again.q);
      EXPECT_EQ(first.q, other.q);
      EXPECT_EQ(first.restarts, other.restarts);
      EXPECT_EQ(first.evaluations, other.evaluations);
    }
  }
}

TEST(SolveBatch, SameAnswersForOneAndTwoThreadsAsSequentialWithSeedPlusIndex) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  const std::vector<Problem> problems = PandaProblems(24, 5);
  SolverOptions opt;
  opt.seed = 42;
  for (const char* name : {"default", "lm", "ceres", "nlopt"}) {
    SCOPED_TRACE(name);
    const std::vector<SolveResult> one = SolveBatch(problems, opt, name, 1);
    const std::vector<SolveResult> two = SolveBatch(problems, opt, name, 2);
    ASSERT_EQ(one.size(), problems.size());
    ASSERT_EQ(two.size(), problems.size());
    auto sequential = MakeSolver(name);
    int converged = 0, restarted = 0;
    for (size_t i = 0; i < problems.size(); ++i) {
      SolverOptions oi = opt;
      oi.seed = opt.seed + i;
      const SolveResult ref = sequential->Solve(problems[i], oi);
      EXPECT_EQ(one[i].q, ref.q) << i;
      EXPECT_EQ(two[i].q, ref.q) << i;
      EXPECT_EQ(two[i].status, ref.status) << i;
      EXPECT_EQ(two[i].restarts, ref.restarts) << i;
      converged += two[i].converged();
      restarted += two[i].restarts > 0;
    }
    EXPECT_EQ(converged, static_cast<int>(problems.size()));
    // The restart generator matters here (some problems need restarts), so the seeds are tested.
    EXPECT_GT(restarted, 0);
  }
}

TEST(SolveBatch, PointerOverloadMoreThreadsThanProblemsAndNullProblems) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  const std::vector<Problem> problems = PandaProblems(3, 8);
  std::vector<const Problem*> ptrs = {&problems[0], nullptr, &problems[2]};
  const std::vector<SolveResult> res = SolveBatch(ptrs, SolverOptions(), "lm", 8);
  ASSERT_EQ(res.size(), 3u);
  EXPECT_TRUE(res[0].converged()) << res[0].message;
  EXPECT_EQ(res[1].status, SolveStatus::kInvalidInput);
  EXPECT_NE(res[1].message.find("problems[1]"), std::string::npos) << res[1].message;
  EXPECT_TRUE(res[2].converged()) << res[2].message;
  EXPECT_TRUE(SolveBatch(std::vector<const Problem*>{}, SolverOptions(), "lm", 2).empty());
}

TEST(SolveBatch, UnknownSolverNameIsInvalidInputForEveryProblem) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  const std::vector<Problem> problems = PandaProblems(2, 8);
  const std::vector<SolveResult> res = SolveBatch(problems, SolverOptions(), "nope", 2);
  ASSERT_EQ(res.size(), 2u);
  for (const SolveResult& r : res) {
    EXPECT_EQ(r.status, SolveStatus::kInvalidInput);
    EXPECT_NE(r.message.find("solver_name"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("nope"), std::string::npos) << r.message;
  }
}

TEST(RunBatch, CallsEveryItemOnceWithAWorkerIndexInRange) {
  EXPECT_EQ(BatchThreads(0, 4), 0);
  EXPECT_EQ(BatchThreads(3, 8), 3);
  EXPECT_EQ(BatchThreads(100, 2), 2);
  EXPECT_GE(BatchThreads(100, 0), 1);
  for (int threads : {1, 2, 3}) {
    const int n = 1000;
    const int workers = BatchThreads(n, threads);
    std::vector<std::atomic<int>> calls(n);
    std::vector<std::atomic<int>> per_worker(workers);
    std::atomic<bool> bad_worker{false};
    RunBatch(n, threads, [&](int w, int i) {
      if (w < 0 || w >= workers) {
        bad_worker = true;
        return;
      }
      calls[i].fetch_add(1);
      per_worker[w].fetch_add(1);
    });
    EXPECT_FALSE(bad_worker);
    for (int i = 0; i < n; ++i) ASSERT_EQ(calls[i].load(), 1) << "item " << i;
    int total = 0;
    for (auto& c : per_worker) total += c.load();
    EXPECT_EQ(total, n);
  }
  RunBatch(0, 2, [](int, int) { ADD_FAILURE() << "no item to run"; });
}

}  // namespace
}  // namespace ikopt
