// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// The embedded default model (data/default_model/panda.urdf, written by the project from
// Franka's published DH parameters) against the shared Panda URDF it replaces
// (../shared/models/panda/panda.urdf): the same names, joint types, mimic, DOF order and limits,
// and the same world pose of every frame at random configurations. Skipped, with the path, when
// the shared file is absent.
#include "io/default_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "io/urdf_loader.h"
#include "skeleton/kinematics.h"
#include "tests/support/test_support.h"

namespace ikopt {
namespace {

constexpr char kSharedPanda[] = "panda/panda.urdf";

TEST(DefaultModel, LoadsWithTheDocumentedDofsAndNoMass) {
  const Skeleton sk = LoadDefaultModel();
  EXPECT_EQ(sk.name(), "panda");
  // 7 arm joints and one finger; the second finger mimics the first.
  ASSERT_EQ(sk.num_dofs(), 8);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(sk.dof_name(i), "panda_joint" + std::to_string(i + 1));
  EXPECT_EQ(sk.dof_name(7), "panda_finger_joint1");
  // No inertials: masses are not published kinematic parameters.
  EXPECT_EQ(sk.TotalMass(), 0.0);
  // panda_link8 at q = 0: the sum of the DH offsets, x = a4 - a5 + a7 = 0.088 and
  // z = d1 + d3 + d5 - d_flange = 0.926 (joint 6 turns the flange down).
  Kinematics kin(sk);
  kin.Update(sk.ZeroConfiguration());
  const Eigen::Vector3d p = kin.FramePosition(sk.GetFrame("panda_link8"));
  EXPECT_NEAR(p.x(), 0.088, 1e-15);
  EXPECT_NEAR(p.y(), 0.0, 1e-15);
  EXPECT_NEAR(p.z(), 0.926, 1e-15);
}

TEST(DefaultModel, SameNamesTypesDofsAndLimitsAsTheSharedPanda) {
  IKOPT_SKIP_WITHOUT_MODELS(kSharedPanda);
  const Skeleton ours = LoadDefaultModel();
  const Skeleton ref = testing::LoadModel(kSharedPanda);
  EXPECT_EQ(ours.dof_names(), ref.dof_names());
  EXPECT_EQ(ours.lower_limits(), ref.lower_limits());
  EXPECT_EQ(ours.upper_limits(), ref.upper_limits());
  ASSERT_EQ(ours.num_frames(), ref.num_frames());
  for (int f = 0; f < ref.num_frames(); ++f) {
    const FrameInfo& r = ref.frame(FrameId{f});
    const std::optional<FrameId> o = ours.FindFrame(r.name);
    ASSERT_TRUE(o) << "no frame " << r.name;
    EXPECT_EQ(ours.frame(*o).is_link, r.is_link) << r.name;
    EXPECT_EQ(ours.frame(ours.frame(*o).parent_link).name, ref.frame(r.parent_link).name) << r.name;
  }
  ASSERT_EQ(ours.num_joints(), ref.num_joints());
  for (int j = 0; j < ref.num_joints(); ++j) {
    const JointInfo& r = ref.joint(JointId{j});
    const std::optional<JointId> id = ours.FindJoint(r.name);
    ASSERT_TRUE(id) << "no joint " << r.name;
    const JointInfo& o = ours.joint(*id);
    SCOPED_TRACE(r.name);
    EXPECT_EQ(o.type, r.type);
    EXPECT_EQ(ours.frame(o.parent_frame).name, ref.frame(r.parent_frame).name);
    EXPECT_EQ(ours.frame(o.child_frame).name, ref.frame(r.child_frame).name);
    EXPECT_EQ(o.first_dof, r.first_dof);
    EXPECT_EQ(o.num_dofs, r.num_dofs);
    ASSERT_EQ(o.mimic_leader.has_value(), r.mimic_leader.has_value());
    if (r.mimic_leader) {
      EXPECT_EQ(ours.joint(*o.mimic_leader).name, ref.joint(*r.mimic_leader).name);
      EXPECT_EQ(o.mimic_multiplier, r.mimic_multiplier);
      EXPECT_EQ(o.mimic_offset, r.mimic_offset);
    }
  }
}

TEST(DefaultModel, EveryFrameHasTheSharedPandasWorldPose) {
  IKOPT_SKIP_WITHOUT_MODELS(kSharedPanda);
  const Skeleton ours = LoadDefaultModel();
  const Skeleton ref = testing::LoadModel(kSharedPanda);
  ASSERT_EQ(ours.dof_names(), ref.dof_names());
  ASSERT_EQ(ours.num_frames(), ref.num_frames());
  std::vector<FrameId> ours_of_ref;
  for (int f = 0; f < ref.num_frames(); ++f) {
    ours_of_ref.push_back(ours.GetFrame(ref.frame(FrameId{f}).name));
  }
  Kinematics kin_ours(ours), kin_ref(ref);
  std::mt19937_64 rng(20240611);
  double worst_p = 0.0, worst_r = 0.0;
  constexpr int kConfigurations = 200;
  for (int trial = 0; trial < kConfigurations; ++trial) {
    // Within the limits (the shared model's; the previous test checks they are ours too).
    const Eigen::VectorXd q = testing::RandomConfiguration(ref, rng);
    kin_ours.Update(q);
    kin_ref.Update(q);
    for (int f = 0; f < ref.num_frames(); ++f) {
      const Eigen::Isometry3d X_WF_ref = kin_ref.FramePose(FrameId{f});
      const Eigen::Isometry3d X_WF_ours = kin_ours.FramePose(ours_of_ref[f]);
      const double ep = (X_WF_ours.translation() - X_WF_ref.translation()).norm();
      const double er =
          Eigen::AngleAxisd(X_WF_ref.linear().transpose() * X_WF_ours.linear()).angle();
      EXPECT_LE(ep, 1e-9) << ref.frame(FrameId{f}).name << " trial " << trial;
      EXPECT_LE(er, 1e-9) << ref.frame(FrameId{f}).name << " trial " << trial;
      worst_p = std::max(worst_p, ep);
      worst_r = std::max(worst_r, er);
    }
  }
  std::cout << "[ default model vs shared panda ] " << ref.num_frames() << " frames, "
            << kConfigurations << " configurations: worst " << worst_p << " m, " << worst_r
            << " rad\n";
}

}  // namespace
}  // namespace ikopt
