// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// A 10 000-DOF serial chain: it builds, its forward kinematics and Jacobians are right, and a
// reachable position goal is solved within a memory bound.
//
// Scalability (docs/robustness.md): the lean LM ("lm", and "default", which picks it for
// unconstrained problems) solves the m × m kernel form when residuals are far fewer than free
// variables (here m = 3, k = 10 000), so it never forms the dense k × k normal equations; the
// damped-least-squares baseline ("dls") factors the m × m matrix J Jᵀ and NLopt's L-BFGS keeps
// O(k) vectors. All three are O(m k) per iteration and are solved with here. Ceres (DENSE_QR on
// the m × k Jacobian, O(k³) per iteration: 14 s at k = 2000) is not feasible at this size and
// is not tried.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>

#include "objectives/position_goal.h"
#include "skeleton/kinematics.h"
#include "skeleton/skeleton.h"
#include "solver/problem.h"
#include "solver/solver.h"
#include "tests/support/test_support.h"

namespace ikopt {
namespace {

constexpr int kDofs = 10000;
constexpr double kLinkLength = 0.001;  // m: the stretched chain is 10 m long

// Peak resident set size of this process so far, bytes (Linux reports ru_maxrss in KiB).
long PeakRssBytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss * 1024L;
}

// Links l0..lN, joint j_i from l_i to l_{i+1}, each 1 mm beyond the previous one along x,
// rotating alternately about z and y (a 3-D chain), limits ±π.
Skeleton LongChain(int n) {
  SkeletonBuilder b("chain" + std::to_string(n));
  for (int i = 0; i <= n; ++i) b.AddLink("l" + std::to_string(i));
  for (int i = 0; i < n; ++i) {
    JointSpec js;
    js.name = "j" + std::to_string(i);
    js.type = JointType::kRevolute;
    js.parent_link = "l" + std::to_string(i);
    js.child_link = "l" + std::to_string(i + 1);
    js.X_PJ.translation() = Eigen::Vector3d(i == 0 ? 0.0 : kLinkLength, 0, 0);
    js.axis = i % 2 == 0 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitY();
    js.lower = -M_PI;
    js.upper = M_PI;
    b.AddJoint(js);
  }
  b.AddFrame("tip", "l" + std::to_string(n),
             Eigen::Isometry3d(Eigen::Translation3d(kLinkLength, 0, 0)));
  return b.Build();
}

TEST(LargeChain, TenThousandDofBuildsEvaluatesAndSolvesWithinMemoryBound) {
  const long rss_before = PeakRssBytes();
  auto sk = std::make_shared<const Skeleton>(LongChain(kDofs));
  ASSERT_EQ(sk->num_dofs(), kDofs);
  const FrameId tip = sk->GetFrame("tip");
  EXPECT_EQ(sk->SupportingDofs(tip).size(), static_cast<size_t>(kDofs));

  // FK at zero: the stretched chain along x, kDofs links of 1 mm (the first joint at 0).
  Kinematics kin(*sk);
  kin.Update(sk->ZeroConfiguration());
  EXPECT_NEAR((kin.FramePosition(tip) - Eigen::Vector3d(kDofs * kLinkLength, 0, 0)).norm(), 0.0,
              1e-9);

  // Jacobian at a curled configuration against central differences on a few columns (all
  // 10 000 would cost 20 000 FK passes).
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> small(-0.002, 0.002);
  Eigen::VectorXd q_target(kDofs);
  for (int i = 0; i < kDofs; ++i) q_target[i] = small(rng);
  kin.Update(q_target);
  const Eigen::Vector3d p_target = kin.FramePosition(tip);
  Eigen::MatrixXd J;
  kin.PointJacobian(tip, Eigen::Vector3d::Zero(), &J);
  ASSERT_EQ(J.rows(), 3);
  ASSERT_EQ(J.cols(), kDofs);
  ASSERT_TRUE(J.allFinite());
  const double h = 1e-6;
  for (int col : {0, 1, 17, kDofs / 2, kDofs - 2, kDofs - 1}) {
    Eigen::VectorXd q = q_target;
    q[col] += h;
    kin.Update(q);
    const Eigen::Vector3d plus = kin.FramePosition(tip);
    q[col] -= 2 * h;
    kin.Update(q);
    const Eigen::Vector3d minus = kin.FramePosition(tip);
    const Eigen::Vector3d fd = (plus - minus) / (2 * h);
    EXPECT_LT((J.col(col) - fd).norm(), 1e-6 * std::max(1.0, fd.norm())) << "column " << col;
  }

  // Solve: reach the curled chain's tip from the stretched (singular) seed, with each backend
  // that scales.
  Problem problem(sk);
  problem.AddGoal(std::make_shared<PositionGoal>(*sk, tip, p_target), 1.0, "tip");
  problem.set_seed(sk->ZeroConfiguration());
  SolverOptions options;
  options.max_iterations = 200;
  options.max_restarts = 2;
  options.position_tolerance = 1e-5;
  for (const char* name : {"default", "dls", "nlopt-lbfgs"}) {
    SCOPED_TRACE(name);
    auto solver = MakeSolver(name);
    ASSERT_NE(solver, nullptr);
    const SolveResult result = solver->Solve(problem, options);
    EXPECT_EQ(result.status, SolveStatus::kConverged) << result.message;
    ASSERT_EQ(result.q.size(), kDofs);
    ASSERT_TRUE(result.q.allFinite());
    kin.Update(result.q);
    EXPECT_LT((kin.FramePosition(tip) - p_target).norm(), 1e-5);
    EXPECT_LE(result.max_constraint_violation, 0.0);
    std::printf("[ measured ] 10000-DOF chain, %s: %s, %d iterations, %d evaluations, %.3f s\n",
                name, SolveStatusName(result.status), result.iterations, result.evaluations,
                result.time_s);
  }

  // The memory bound: everything above is O(k) (the largest arrays are 3 × 10 000 Jacobians;
  // the dense k × k normal matrix, 800 MB here, must never be formed), so the growth of the
  // peak RSS stays below the documented 128 MiB (measured 26 MiB, docs/robustness.md). Under
  // AddressSanitizer the allocator's quarantine and shadow memory add their own share.
#if defined(__has_feature)  // clang
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define IKOPT_LARGE_CHAIN_SANITIZED 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__) || \
    defined(IKOPT_LARGE_CHAIN_SANITIZED)
  constexpr long kBoundBytes = 1L << 30;
#else
  constexpr long kBoundBytes = 128L << 20;
#endif
  const long growth = PeakRssBytes() - rss_before;
  std::printf("[ measured ] 10000-DOF chain: peak RSS growth %.1f MiB (bound %ld MiB)\n",
              growth / 1048576.0, kBoundBytes >> 20);
  EXPECT_LT(growth, kBoundBytes);
}

}  // namespace
}  // namespace ikopt
