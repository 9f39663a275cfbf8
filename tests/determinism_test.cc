// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Determinism (DESIGN.md): the same problems solved twice, and with 1 and 2 threads, give
// bit-identical results: the same configuration to the last bit, the same status, iterations,
// evaluations, restarts, cost and message. Only time_s may differ. No wall-clock limit is set
// (that one is machine-dependent by nature).
#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "objectives/pose_goal.h"
#include "objectives/position_goal.h"
#include "solver/batch.h"
#include "solver/solver.h"
#include "tests/support/test_support.h"

namespace ikopt {
namespace {

bool SameBits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<size_t>(a.size())) == 0;
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Compares everything but time_s; returns "" or what differs.
std::string Difference(const SolveResult& a, const SolveResult& b) {
  if (!SameBits(a.q, b.q)) return "q";
  if (a.status != b.status) return "status";
  if (a.message != b.message) return "message: '" + a.message + "' vs '" + b.message + "'";
  if (!SameBits(a.cost, b.cost)) return "cost";
  if (a.iterations != b.iterations) return "iterations";
  if (a.evaluations != b.evaluations) return "evaluations";
  if (a.restarts != b.restarts) return "restarts";
  if (!SameBits(a.max_constraint_violation, b.max_constraint_violation)) return "violation";
  if (a.solutions.size() != b.solutions.size()) return "number of solutions";
  for (size_t i = 0; i < a.solutions.size(); ++i) {
    if (!SameBits(a.solutions[i], b.solutions[i])) return "solution " + std::to_string(i);
  }
  if (a.terms.size() != b.terms.size()) return "number of terms";
  for (size_t i = 0; i < a.terms.size(); ++i) {
    if (!SameBits(a.terms[i].residual, b.terms[i].residual))
      return "residual of term " + a.terms[i].name;
  }
  return "";
}

// n problems on the panda: pose targets from random configurations (reachable), every fifth
// one a position target 2 m away (unreachable: exercises every restart and the best-effort
// path), seeds at mid-limit or random.
std::vector<Problem> PandaProblems(int n, std::uint64_t rng_seed) {
  auto sk = std::make_shared<const Skeleton>(testing::LoadModel("panda/panda.urdf"));
  const FrameId tip = sk->GetFrame("panda_hand_tcp");
  Kinematics kin(*sk);
  std::mt19937_64 rng(rng_seed);
  std::vector<Problem> problems;
  problems.reserve(n);
  for (int i = 0; i < n; ++i) {
    kin.Update(testing::RandomConfiguration(*sk, rng));
    Problem p(sk);
    if (i % 5 == 4) {
      p.AddGoal(std::make_shared<PositionGoal>(*sk, tip, Eigen::Vector3d(2.0, 0.5, 0.3)));
    } else {
      p.AddGoal(std::make_shared<PoseGoal>(*sk, tip, kin.FramePose(tip)));
    }
    if (i % 3 == 0) p.set_seed(testing::RandomConfiguration(*sk, rng));
    problems.push_back(std::move(p));
  }
  return problems;
}

void ExpectIdentical(const std::vector<SolveResult>& a, const std::vector<SolveResult>& b,
                     const std::string& what) {
  ASSERT_EQ(a.size(), b.size());
  int differing = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    const std::string d = Difference(a[i], b[i]);
    if (!d.empty() && ++differing <= 5) ADD_FAILURE() << what << ": problem " << i << ": " << d;
  }
  EXPECT_EQ(differing, 0) << what;
}

TEST(Determinism, ThousandProblemsTwiceAndOnOneAndTwoThreadsAreBitIdentical) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  const std::vector<Problem> problems = PandaProblems(1000, 2024);
  SolverOptions options;
  options.max_restarts = 5;  // unreachable targets try every restart: keep that cheap
  options.seed = 99;
  const auto one = SolveBatch(problems, options, "default", 1);
  const auto two = SolveBatch(problems, options, "default", 2);
  const auto two_again = SolveBatch(problems, options, "default", 2);
  const auto one_again = SolveBatch(problems, options, "default", 1);
  ExpectIdentical(one, two, "1 vs 2 threads");
  ExpectIdentical(two, two_again, "2 threads twice");
  ExpectIdentical(one, one_again, "1 thread twice");

  // The test is only meaningful if the solves do real work: most converge, the unreachable
  // ones do not, and restarts happened.
  int converged = 0, restarted = 0;
  for (const SolveResult& r : one) {
    converged += r.converged();
    restarted += r.restarts > 0;
  }
  EXPECT_GT(converged, 700);
  EXPECT_LT(converged, 1000);
  EXPECT_GT(restarted, 200);
}

TEST(Determinism, BatchEqualsOneSolverReusedSequentially) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  // A Solve depends only on (problem, options): a single solver object reused for every
  // problem, in reverse order, gives what the batch gives (problem i with seed options.seed + i).
  const std::vector<Problem> problems = PandaProblems(200, 7);
  SolverOptions options;
  options.max_restarts = 5;
  options.seed = 12345;
  for (const std::string solver_name : {"default", "ceres", "nlopt"}) {
    SCOPED_TRACE(solver_name);
    const auto batch = SolveBatch(problems, options, solver_name, 2);
    auto solver = MakeSolver(solver_name);
    std::vector<SolveResult> sequential(problems.size());
    for (int i = static_cast<int>(problems.size()) - 1; i >= 0; --i) {
      SolverOptions o = options;
      o.seed = options.seed + static_cast<std::uint64_t>(i);
      sequential[i] = solver->Solve(problems[i], o);
    }
    ExpectIdentical(batch, sequential, solver_name + ": batch vs sequential");
  }
}

TEST(Determinism, DifferentRestartSeedsChangeRestartsOnly) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  // The restart seed matters (the generator is really used): on unreachable targets the
  // attempts after the first differ between seeds, so the best-effort poses differ, while a
  // first-attempt success is unaffected.
  const std::vector<Problem> problems = PandaProblems(50, 3);
  SolverOptions a, b;
  a.max_restarts = b.max_restarts = 5;
  a.seed = 1;
  b.seed = 2;
  const auto ra = SolveBatch(problems, a, "default", 1);
  const auto rb = SolveBatch(problems, b, "default", 1);
  int differ = 0;
  for (size_t i = 0; i < problems.size(); ++i) {
    if (ra[i].restarts == 0 && rb[i].restarts == 0) {
      EXPECT_EQ(Difference(ra[i], rb[i]), "") << i;
    }
    differ += !SameBits(ra[i].q, rb[i].q);
  }
  EXPECT_GT(differ, 0);
}

}  // namespace
}  // namespace ikopt
