// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// One CollisionGoal (and one CollisionModel) shared by problems solved on several threads at
// once: the results equal the single-threaded ones bit for bit (the goal holds no mutable
// state). Labelled `threads`, so the tsan preset runs it under ThreadSanitizer.
#include <gtest/gtest.h>

#include "io/collision_loader.h"
#include "objectives/collision_goal.h"
#include "objectives/position_goal.h"
#include "solver/batch.h"
#include "support/test_support.h"

namespace ikopt {
namespace {

TEST(CollisionThreads, SharedGoalGivesTheSameResultsOnFourThreads) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf", "panda/meshes/collision/link0.stl");
  const auto sk = std::make_shared<const Skeleton>(testing::LoadModel("panda/panda.urdf"));
  const auto setup = LoadUrdfCollision(testing::ModelPath("panda/panda.urdf"), *sk);
  ASSERT_TRUE(setup.ok()) << setup.error();
  CollisionGoalOptions o;
  o.margin = 0.01;
  CollisionObstacle table;
  table.name = "table";
  table.shape = Shape::Box(Eigen::Vector3d(0.6, 1.0, 0.2));
  table.X_PS.translation() = Eigen::Vector3d(0.6, 0.0, 0.1);
  o.obstacles = {table};
  const auto goal = std::make_shared<CollisionGoal>(*sk, setup->model, setup->allowed, o);
  std::vector<Problem> problems;
  for (int k = 0; k < 8; ++k) {
    Problem p(sk);
    const Eigen::Vector3d target(0.45 + 0.02 * k, -0.15 + 0.04 * k, 0.28 + 0.01 * k);
    p.AddGoal(std::make_shared<PositionGoal>(*sk, sk->GetFrame("panda_link8"), target));
    p.AddGoal(goal);
    problems.push_back(std::move(p));
  }
  const auto serial = SolveBatch(problems, SolverOptions(), "default", 1);
  const auto parallel = SolveBatch(problems, SolverOptions(), "default", 4);
  ASSERT_EQ(serial.size(), parallel.size());
  int converged = 0;
  for (size_t i = 0; i < serial.size(); ++i) {
    EXPECT_EQ(serial[i].status, parallel[i].status) << i;
    EXPECT_EQ(serial[i].q, parallel[i].q) << i;
    converged += serial[i].converged();
  }
  EXPECT_GE(converged, 6);
}

}  // namespace
}  // namespace ikopt
