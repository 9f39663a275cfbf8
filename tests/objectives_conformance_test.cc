// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// The conformance test every goal type goes through (STYLE.md rule 8). Goal types enrol through
// tests/support/goal_registry.cc; the first test fails if the registry and the goal-file reader
// disagree on the set of types, so a new goal cannot skip these checks.
//   - type() is the registered name; num_residuals() entries are written, no more, no fewer;
//     Evaluate works on a strided block of a bigger Jacobian (as the problem evaluator passes);
//   - the residual is zero at the configuration the goal was taken from (FK at random θ*);
//   - a term whose residual_independent_of_jacobian() writes the same residual bits with J as
//     without;
//   - the analytic Jacobian matches central finite differences to 1e-6 (relative) at 50 random
//     configurations on Panda, Atlas (floating base) and a skeleton with every joint type, away
//     from documented kinks (the checker skips columns whose one-sided quotients disagree; at
//     most 10% of configurations may be skipped).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <random>
#include <set>

#include "io/goal_file.h"
#include "objectives/gradient_check.h"
#include "tests/support/goal_registry.h"
#include "tests/support/test_support.h"

namespace ikopt {
namespace {

using testing::AllGoalFactories;
using testing::GoalFactory;

TEST(ObjectivesConformance, RegistryCoversEveryGoalFileType) {
  std::set<std::string> registry;
  for (const GoalFactory& f : AllGoalFactories()) {
    EXPECT_TRUE(registry.insert(f.type).second) << "registered twice: " << f.type;
  }
  const std::vector<std::string> reader = GoalFileGoalTypes();
  const std::set<std::string> file_types(reader.begin(), reader.end());
  for (const std::string& t : file_types) {
    EXPECT_TRUE(registry.count(t)) << "goal type '" << t
                                   << "' is read from goal files but has no factory in "
                                      "tests/support/goal_registry.cc";
  }
  for (const std::string& t : registry) {
    EXPECT_TRUE(file_types.count(t))
        << "goal type '" << t << "' has a factory but the goal-file reader does not know it";
  }
  EXPECT_GE(registry.size(), 15u);
}

struct Model {
  std::string name;
  Skeleton skeleton;
};

std::vector<Model> Models() {
  std::vector<Model> m;
  m.push_back({"panda", testing::LoadModel("panda/panda.urdf")});
  m.push_back({"atlas", testing::LoadModel("atlas/atlas_minimal_contact.urdf", true)});
  m.push_back({"mixed", testing::MixedJointSkeleton()});
  return m;
}

constexpr int kConfigurations = 50;
constexpr double kJacobianTolerance = 1e-6;

TEST(ObjectivesConformance, EveryGoalOnEveryModel) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf", "atlas/atlas_minimal_contact.urdf");
  const std::vector<Model> models = Models();
  for (const GoalFactory& factory : AllGoalFactories()) {
    for (const Model& model : models) {
      SCOPED_TRACE(factory.type + " on " + model.name);
      const Skeleton& sk = model.skeleton;
      const int n = sk.num_dofs();
      std::mt19937_64 rng(std::hash<std::string>{}(factory.type + model.name) % 100003);
      Kinematics kin(sk);
      int skipped = 0, checked = 0, active = 0;
      double worst = 0.0;
      for (int trial = 0; trial < kConfigurations; ++trial) {
        const Eigen::VectorXd q_star = testing::RandomGoalConfiguration(sk, rng);
        kin.Update(q_star);
        const ObjectivePtr goal = factory.make(sk, kin, rng);
        ASSERT_TRUE(goal);
        ASSERT_EQ(goal->type(), factory.type);
        const int m = goal->num_residuals();
        ASSERT_GT(m, 0);

        // Zero at the configuration it was taken from; sizes written exactly, into a strided
        // block of a bigger stacked Jacobian.
        const double sentinel = 12345.0;
        Eigen::VectorXd r_buf = Eigen::VectorXd::Constant(m + 4, sentinel);
        Eigen::MatrixXd J_buf = Eigen::MatrixXd::Constant(m + 4, n, sentinel);
        J_buf.middleRows(2, m).setZero();
        {
          Eigen::Ref<Eigen::MatrixXd> J_block(J_buf.middleRows(2, m));
          goal->Evaluate(kin, r_buf.segment(2, m), &J_block);
        }
        EXPECT_TRUE((r_buf.head<2>().array() == sentinel).all() &&
                    (r_buf.tail<2>().array() == sentinel).all())
            << "wrote outside its residual block";
        EXPECT_TRUE((J_buf.topRows<2>().array() == sentinel).all() &&
                    (J_buf.bottomRows<2>().array() == sentinel).all())
            << "wrote outside its Jacobian block";
        EXPECT_LE(r_buf.segment(2, m).cwiseAbs().maxCoeff(), 1e-9)
            << "residual not zero at the attained configuration: "
            << r_buf.segment(2, m).transpose();
        const GoalError e0 = goal->ErrorOf(r_buf.segment(2, m));
        EXPECT_LE(std::max({e0.position, e0.rotation, e0.other}), 1e-8);

        // AppendFrames is honest: FK restricted to the frames it declares (the rest of the
        // tree left stale at another configuration) gives the same residual and Jacobian.
        std::vector<FrameId> frames;
        if (goal->AppendFrames(&frames)) {
          const Eigen::VectorXd q = testing::RandomGoalConfiguration(sk, rng);
          Kinematics full(sk), restricted(sk);
          restricted.Update(testing::RandomGoalConfiguration(sk, rng));  // stale elsewhere
          if (frames.empty()) frames.push_back(sk.root_frame());
          restricted.SetActiveFrames(frames);
          full.Update(q);
          restricted.Update(q);
          Eigen::VectorXd r_full, r_restricted;
          Eigen::MatrixXd J_full, J_restricted;
          EvaluateObjective(*goal, full, &r_full, &J_full);
          EvaluateObjective(*goal, restricted, &r_restricted, &J_restricted);
          EXPECT_EQ(r_full, r_restricted) << "reads a frame it did not declare";
          EXPECT_EQ(J_full, J_restricted) << "reads a frame it did not declare";
        }

        // A term that says its residual does not depend on whether J is asked for writes the
        // same bits both ways (the problem evaluator's report then reuses the residual of an
        // evaluation with J).
        if (goal->residual_independent_of_jacobian()) {
          kin.Update(testing::RandomGoalConfiguration(sk, rng));
          Eigen::VectorXd r_with, r_without;
          Eigen::MatrixXd J_with;
          EvaluateObjective(*goal, kin, &r_with, &J_with);
          EvaluateObjective(*goal, kin, &r_without, nullptr);
          ASSERT_EQ(r_with.size(), r_without.size());
          EXPECT_EQ(0, std::memcmp(r_with.data(), r_without.data(), sizeof(double) * m))
              << "residual_independent_of_jacobian() but the residual differs: "
              << (r_with - r_without).transpose();
        }

        // Jacobian against central differences at an independent random configuration.
        const Eigen::VectorXd q = testing::RandomGoalConfiguration(sk, rng);
        const GradientCheckResult check = CheckObjectiveJacobian(*goal, sk, q);
        EXPECT_TRUE(check.problem.empty()) << check.problem;
        if (!check.kinked_columns.empty()) {
          ++skipped;
          continue;
        }
        ++checked;
        if (check.residual.cwiseAbs().maxCoeff() > 0.0) ++active;
        worst = std::max(worst, check.max_relative_error);
        EXPECT_LE(check.max_relative_error, kJacobianTolerance)
            << "trial " << trial << " worst entry (" << check.worst_row << ", "
            << sk.dof_name(std::max(0, check.worst_col)) << "): analytic "
            << check.analytic(check.worst_row, check.worst_col) << " numeric "
            << check.numeric(check.worst_row, check.worst_col);
      }
      EXPECT_LE(skipped, kConfigurations / 10) << "too many configurations near a kink";
      // The check must be informative: the goal is active (r != 0) at a fair share of the
      // configurations.
      EXPECT_GE(active, checked / 4) << "goal inactive at most test configurations";
      char summary[160];
      std::snprintf(summary, sizeof(summary), "worst %.2e, checked %d, active %d, kinked %d", worst,
                    checked, active, skipped);
      RecordProperty(factory.type + "_" + model.name, summary);
    }
  }
}

}  // namespace
}  // namespace ikopt
