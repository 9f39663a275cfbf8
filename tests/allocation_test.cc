// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Heap allocations of a solve (issue #17): Solver::Solve(problem, options, &result) on the
// default path (lean LM, one priority level) allocates nothing once an earlier solve on the
// same skeleton has sized the solver's and the result's buffers, and it gives the by-value
// Solve's answer bit for bit. Counted with bench/allocation_counter.h (every malloc of the
// process on this thread); skipped in sanitizer builds, which replace malloc themselves.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <random>
#include <vector>

#include "bench/allocation_counter.h"
#include "objectives/pose_goal.h"
#include "objectives/position_goal.h"
#include "solver/solver.h"
#include "tests/support/test_support.h"

namespace ikopt {
namespace {

enum class Seed { kMid, kNear, kAt };

// Pose targets FK(q) of random configurations q. kMid: solved from the mid-limit seed (the
// TRAC-IK protocol: restarts happen); kNear: from q + δ, |δ_i| ≤ 0.1 rad; kAt: from q itself.
std::vector<Problem> PoseProblems(const std::string& model, const std::string& tip_name,
                                  const std::vector<std::string>& locked, Seed seed, int count,
                                  std::uint64_t rng_seed) {
  auto sk = std::make_shared<const Skeleton>(testing::LoadModel(model));
  const FrameId tip = sk->GetFrame(tip_name);
  Kinematics kin(*sk);
  std::mt19937_64 rng(rng_seed);
  std::uniform_real_distribution<double> delta(-0.1, 0.1);
  std::vector<Problem> problems;
  for (int i = 0; i < count; ++i) {
    Problem p(sk);
    for (const std::string& dof : locked) p.bounds().Lock(*sk, dof, p.seed()[sk->GetDof(dof)]);
    const Eigen::VectorXd q = p.bounds().Project(testing::RandomConfiguration(*sk, rng));
    if (seed == Seed::kAt) p.set_seed(q);
    if (seed == Seed::kNear) {
      Eigen::VectorXd s = q;
      for (int k = 0; k < s.size(); ++k) s[k] += delta(rng);
      p.set_seed(p.bounds().Project(s));
    }
    kin.Update(q);
    p.AddGoal(std::make_shared<PoseGoal>(*sk, tip, kin.FramePose(tip)));
    problems.push_back(std::move(p));
  }
  return problems;
}

#define IKOPT_SKIP_WITHOUT_COUNTER()                                                         \
  do {                                                                                       \
    if (!AllocationCounterActive())                                                          \
      GTEST_SKIP() << "the allocation counter is not available in sanitizer builds";         \
  } while (false)

TEST(Allocations, TheCounterSeesMallocNewAndEigen) {
  IKOPT_SKIP_WITHOUT_COUNTER();
  const std::int64_t before = AllocationCount();
  std::vector<double> v(100, 1.0);
  Eigen::VectorXd x = Eigen::VectorXd::Ones(50);
  auto p = std::make_unique<int>(3);
  const std::int64_t counted = AllocationCount() - before;
  EXPECT_EQ(counted, 3) << v.size() + x.size() + *p;
}

// Solves every problem twice with one solver into one result (the first pass sizes the
// buffers) and returns the allocations of the second pass; checks each answer against a fresh
// solver's by-value Solve.
std::int64_t SteadyStateAllocations(const std::vector<Problem>& problems,
                                    const SolverOptions& options, int* converged) {
  auto solver = MakeSolver("default");
  auto reference = MakeSolver("default");
  SolveResult r;
  for (const Problem& p : problems) solver->Solve(p, options, &r);
  std::int64_t total = 0;
  *converged = 0;
  for (const Problem& p : problems) {
    const std::int64_t before = AllocationCount();
    solver->Solve(p, options, &r);
    total += AllocationCount() - before;
    const SolveResult expected = reference->Solve(p, options);
    EXPECT_EQ(r.status, expected.status);
    EXPECT_EQ(r.q, expected.q);  // bit for bit
    EXPECT_EQ(r.iterations, expected.iterations);
    EXPECT_EQ(r.restarts, expected.restarts);
    EXPECT_EQ(r.message, expected.message);
    EXPECT_EQ(r.terms.size(), expected.terms.size());
    EXPECT_EQ(r.cost, expected.cost);
    *converged += r.converged();
  }
  return total;
}

TEST(Allocations, SteadyStatePandaSolvesAllocateNothing) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  IKOPT_SKIP_WITHOUT_COUNTER();
  const SolverOptions options;
  for (Seed seed : {Seed::kMid, Seed::kNear, Seed::kAt}) {
    const auto problems = PoseProblems("panda/panda.urdf", "panda_link8",
                                       {"panda_finger_joint1"}, seed, 60, 11);
    int converged = 0;
    EXPECT_EQ(SteadyStateAllocations(problems, options, &converged), 0)
        << "seed set " << static_cast<int>(seed);
    EXPECT_EQ(converged, 60);
  }
}

TEST(Allocations, SteadyStateIiwaSolvesAllocateNothing) {
  IKOPT_SKIP_WITHOUT_MODELS("iiwa14/iiwa14_no_collision.urdf");
  IKOPT_SKIP_WITHOUT_COUNTER();
  const SolverOptions options;
  const auto problems = PoseProblems("iiwa14/iiwa14_no_collision.urdf", "iiwa_link_ee", {},
                                     Seed::kMid, 60, 12);
  int converged = 0;
  EXPECT_EQ(SteadyStateAllocations(problems, options, &converged), 0);
  EXPECT_EQ(converged, 60);
}

// One result reused across an invalid problem, another skeleton and back: every answer is the
// by-value one (nothing of the previous solve leaks into the next).
TEST(Allocations, AReusedResultCarriesNothingOver) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf", "iiwa14/iiwa14_no_collision.urdf");
  const SolverOptions options;
  auto panda = PoseProblems("panda/panda.urdf", "panda_link8", {"panda_finger_joint1"},
                            Seed::kMid, 3, 21);
  const auto iiwa = PoseProblems("iiwa14/iiwa14_no_collision.urdf", "iiwa_link_ee", {},
                                 Seed::kMid, 2, 22);
  Problem invalid = panda[2];
  invalid.set_seed(Eigen::VectorXd::Zero(3));  // invalid input: the seed's size
  const std::vector<const Problem*> sequence = {&panda[0], &invalid, &iiwa[0], &panda[1],
                                                &iiwa[1], &panda[2]};
  auto solver = MakeSolver("default");
  SolveResult r;
  for (const Problem* p : sequence) {
    solver->Solve(*p, options, &r);
    const SolveResult expected = MakeSolver("default")->Solve(*p, options);
    EXPECT_EQ(r.status, expected.status);
    EXPECT_EQ(r.message, expected.message);
    EXPECT_EQ(r.q, expected.q);
    EXPECT_EQ(r.terms.size(), expected.terms.size());
    EXPECT_EQ(r.levels.size(), expected.levels.size());
    EXPECT_EQ(r.solutions.size(), expected.solutions.size());
    EXPECT_EQ(r.evaluations, expected.evaluations);
    for (size_t i = 0; i < r.terms.size() && i < expected.terms.size(); ++i) {
      EXPECT_EQ(r.terms[i].residual, expected.terms[i].residual);
      EXPECT_EQ(r.terms[i].name, expected.terms[i].name);
    }
  }
}

}  // namespace
}  // namespace ikopt
